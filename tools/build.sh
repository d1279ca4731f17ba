#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds revsph
# (Release) in ./build. Usage: bash tools/build.sh [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
# With MPI (the installer brings Open MPI): the same binary also runs alone.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DREVSPH_MPI=ON "$@" >/dev/null
cmake --build build -j "$(nproc)"
