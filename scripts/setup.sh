#!/usr/bin/env bash
# Installs the Debian 12 packages porepack builds with (skipping those already installed) and
# builds it in Release (build/release). Safe to run again: it installs and rebuilds only what changed.
#   scripts/setup.sh           build and test dependencies
#   scripts/setup.sh --bench   also what the bench/ scripts need (python3-matplotlib, linux-perf, python3-gmsh)
#   scripts/setup.sh --fuzz    also clang and its compiler-rt (libFuzzer, the sanitizers' runtime) for scripts/fuzz.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bench=0 fuzz=0
for arg in "$@"; do
  case "$arg" in
    --bench) bench=1 ;;
    --fuzz) fuzz=1 ;;
    *) echo "setup.sh: unknown option '$arg'; allowed: --bench, --fuzz" >&2; exit 2 ;;
  esac
done

packages=(
  g++ cmake ninja-build pkg-config          # toolchain
  libeigen3-dev libgsl-dev libfftw3-dev     # packer: vectors, normal quantiles, MT19937, the correlated field
  libfmt-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev  # scene, command line, JSON
  libvtk9-dev                               # packing.vtp
  libgtest-dev libgmock-dev shellcheck      # tests (shellcheck: every script porepack writes or ships)
  openfoam                                  # v1912: blockMesh, snappyHexMesh, simpleFoam, Open MPI (the flow stage)
)
((bench)) && packages+=(python3-matplotlib python3-numpy time linux-perf python3-gmsh)  # gmsh: bench/gmsh_route.py
((fuzz)) && packages+=(clang libclang-rt-14-dev)  # Debian 12's clang 14; libFuzzer's runtime is in compiler-rt
# Debian's OpenFOAM programs need WM_PROJECT_DIR; the cases porepack writes set it themselves (run_functions).

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake --preset release >/dev/null
cmake --build --preset release
echo "setup: built $(pwd)/build/release/bin/porepack"
# setup.sh writes nothing outside the repository: put the command on PATH in your shell if you like.
case ":$PATH:" in
  *":$(pwd)/build/release/bin:"*) ;;
  *) echo "setup: to call it as porepack: export PATH=\"$(pwd)/build/release/bin:\$PATH\"" ;;
esac
