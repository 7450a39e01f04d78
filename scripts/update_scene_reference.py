#!/usr/bin/python3
"""Writes the key tables of docs/scene-reference.md from `porepack keys` (scene/keys.cpp, the one table of every
scene key). Run it after changing that table; the SceneKeys tests fail until the page matches.

    scripts/update_scene_reference.py [build/release/bin/porepack]
"""
import pathlib
import re
import subprocess
import sys

root = pathlib.Path(__file__).resolve().parent.parent
binary = sys.argv[1] if len(sys.argv) > 1 else str(root / "build/release/bin/porepack")
generated = subprocess.run([binary, "keys"], check=True, capture_output=True, text=True).stdout
tables = {}  # heading line -> table text
parts = re.split(r"^(## .*)$", generated, flags=re.M)
for heading, body in zip(parts[1::2], parts[2::2]):
    tables[heading.strip()] = body.strip() + "\n"

page = root / "docs/scene-reference.md"
lines = page.read_text().split("\n")
out, heading, i = [], None, 0
while i < len(lines):
    line = lines[i]
    if line.startswith("## "):
        heading = line.strip()
    if line.startswith("| key |") and heading in tables:
        out.extend(tables.pop(heading).rstrip("\n").split("\n"))
        while i < len(lines) and lines[i].startswith("|"):
            i += 1
        continue
    out.append(line)
    i += 1
if tables:
    sys.exit(f"docs/scene-reference.md has no table under {', '.join(tables)}")
page.write_text("\n".join(out))
print(f"wrote {page.relative_to(root)}")
