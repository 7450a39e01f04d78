#!/usr/bin/env bash
# Builds the debug preset (clang, assertions on, -O1, AddressSanitizer and UndefinedBehaviorSanitizer, any report fatal)
# and runs the unit, CLI, hard-case and fuzz-corpus tests in it. The openfoam tests are left out: what they add
# is OpenFOAM's own run, which the release suite covers.
#   scripts/sanitizers.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
[[ $# -eq 0 ]] || { echo "sanitizers.sh: takes no arguments, got '$*'" >&2; exit 2; }
# clang: its -O1 sanitizer build took 3 min 48 s here; gcc's had done 31 of its 82 steps after about 10 minutes.
command -v clang++ >/dev/null || { echo "sanitizers.sh: clang++ not found; run scripts/setup.sh --fuzz" >&2; exit 2; }
cmake --preset debug >/dev/null
cmake --build --preset debug
# Leaks are reported too (LeakSanitizer); halt_on_error keeps the first report readable.
ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset debug -LE openfoam
