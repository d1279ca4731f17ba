#!/usr/bin/env bash
# Builds the engine and revsph_verify in other ways and runs `verify` with
# each: the same bits are promised for every compiler, optimisation level
# and CPU architecture with IEEE double, and their absence when the
# floating-point flags are broken. One line per variant, and exit 0 only if
# every variant does what it should (pass, or for the broken flags fail).
#
#   bash tools/verify_builds.sh [VARIANT ...]     (default: all)
#
# Variants (build folders under build-verify/, or $REVSPH_VERIFY_BUILDS when set):
#   gcc-O0, gcc-O2, clang-O2   native builds at other optimisation levels / another compiler: must pass
#   gcc-contract               -ffp-contract=fast -mfma: FMA contraction on: must fail
#   gcc-fast-math              -ffast-math: must be refused at compile time (portable_math.hpp)
#   aarch64                    cross-built (g++-aarch64-linux-gnu), run under qemu-user: must pass
#   aarch64-contract           the same with -ffp-contract=fast (aarch64 fuses by default): must fail
# Installs what it needs (tools/install-deps.sh; the cross compiler and
# qemu for the aarch64 variants).
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
builds=${REVSPH_VERIFY_BUILDS:-build-verify}
bash tools/install-deps.sh || exit 2
variants=("$@")
[ ${#variants[@]} -eq 0 ] && variants=(gcc-O0 clang-O2 gcc-contract gcc-fast-math aarch64 aarch64-contract)
jobs=$(nproc)
failures=0

need_packages() {
  local missing=()
  for package in "$@"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo_prefix=""
  [ "$(id -u)" -ne 0 ] && sudo_prefix="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo_prefix apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
}

# native VARIANT CXX OPTIMISATION FP_FLAGS: configure and build revsph_verify.
native() {
  local dir="$builds/$1"
  CXX=$2 cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DREVSPH_WITH_IO=OFF -DBUILD_TESTING=OFF \
    -DREVSPH_OPTIMIZATION="$3" -DREVSPH_FLOATING_POINT_FLAGS="$4" > "$dir.log" 2>&1 &&
    cmake --build "$dir" -j "$jobs" --target revsph_verify >> "$dir.log" 2>&1
}

# cross VARIANT FP_FLAGS: the engine's sources compiled for aarch64 directly
# (header-only toml++, Eigen and Boost from the host's headers).
cross() {
  local dir="$builds/$1"
  need_packages g++-aarch64-linux-gnu qemu-user || return 1
  mkdir -p "$dir/include"
  ln -sfn /usr/include/eigen3/Eigen "$dir/include/Eigen"
  ln -sfn /usr/include/boost "$dir/include/boost"
  ln -sfn /usr/include/toml++ "$dir/include/toml++"
  # The generated sources (golden hashes, default scene) of a native configure.
  cmake -S . -B "$dir/configure" -DREVSPH_WITH_IO=OFF -DBUILD_TESTING=OFF > "$dir.log" 2>&1 || return 1
  local sources=(src/lattice.cpp src/names.cpp src/scene.cpp src/scene_values.cpp src/setup.cpp src/footprint.cpp
                 src/engine.cpp src/engine_2d.cpp src/engine_3d.cpp src/json.cpp src/integrator.cpp src/ranks.cpp
                 src/verify/verify_cases.cpp src/cli/verify_main.cpp src/cli/verify_command.cpp
                 "$dir/configure/generated/default_scene.cpp" "$dir/configure/generated/golden_hashes.cpp")
  local objects=()
  local flags=(-std=gnu++20 -O3 $2 -fopenmp -Wall -Wextra -Iinclude -isystem "$dir/include" -DTOML_HEADER_ONLY=1
               -DREVSPH_VERSION=\"cross\" -DREVSPH_GIT_COMMIT=\"$(git rev-parse --short HEAD 2>/dev/null || echo unknown)\")
  local pids=()
  for source in "${sources[@]}"; do
    local object="$dir/$(basename "$source" .cpp).o"
    objects+=("$object")
    aarch64-linux-gnu-g++ "${flags[@]}" -c "$source" -o "$object" >> "$dir.log" 2>&1 &
    pids+=($!)
    if [ ${#pids[@]} -ge "$jobs" ]; then wait "${pids[0]}" || return 1; pids=("${pids[@]:1}"); fi
  done
  for pid in "${pids[@]}"; do wait "$pid" || return 1; done
  aarch64-linux-gnu-g++ -fopenmp "${objects[@]}" -o "$dir/revsph_verify" >> "$dir.log" 2>&1
}

built_or_fail() { # VARIANT: reports a build that failed
  echo "FAIL $1: the build failed ($builds/$1.log)"
  failures=$((failures + 1))
}

# run VARIANT EXPECTATION BINARY...: runs verify; EXPECTATION pass or fail.
run() {
  local variant=$1 expected=$2
  shift 2
  "$@" --cases "$root/cases" --threads 2 > "$builds/$variant.verify.txt" 2>&1
  local code=$?
  local summary
  summary=$(grep "^verify: .* pass in" "$builds/$variant.verify.txt" || echo "no summary (exit $code)")
  local got=fail
  [ $code -eq 0 ] && got=pass
  if [ "$got" = "$expected" ]; then
    echo "ok   $variant: verify gives $got as it should: $summary"
  else
    echo "FAIL $variant: verify gives $got, expected $expected: $summary ($builds/$variant.verify.txt)"
    failures=$((failures + 1))
  fi
}

mkdir -p "$builds"
for variant in "${variants[@]}"; do
  binary="$builds/$variant/revsph_verify"
  case "$variant" in
    gcc-O0) if native "$variant" g++ -O0 "-ffp-contract=off -fno-fast-math"; then run "$variant" pass "$binary"; else built_or_fail "$variant"; fi ;;
    gcc-O2) if native "$variant" g++ -O2 "-ffp-contract=off -fno-fast-math"; then run "$variant" pass "$binary"; else built_or_fail "$variant"; fi ;;
    clang-O2)
      need_packages clang
      if native "$variant" clang++ -O2 "-ffp-contract=off -fno-fast-math"; then run "$variant" pass "$binary"; else built_or_fail "$variant"; fi ;;
    gcc-contract)
      if native "$variant" g++ -O3 "-ffp-contract=fast -mfma"; then run "$variant" fail "$binary"; else built_or_fail "$variant"; fi ;;
    gcc-fast-math)
      if native "$variant" g++ -O3 "-ffast-math"; then
        run "$variant" fail "$binary"
      elif grep -q "fast-math" "$builds/$variant.log"; then
        echo "ok   $variant: refused at compile time: $(grep -m1 -o '#error.*' "$builds/$variant.log")"
      else
        built_or_fail "$variant"
      fi ;;
    aarch64)
      if cross "$variant" "-ffp-contract=off -fno-fast-math"; then
        run "$variant" pass qemu-aarch64 -L /usr/aarch64-linux-gnu "$binary"
      else built_or_fail "$variant"; fi ;;
    aarch64-contract)
      if cross "$variant" "-ffp-contract=fast"; then
        run "$variant" fail qemu-aarch64 -L /usr/aarch64-linux-gnu "$binary"
      else built_or_fail "$variant"; fi ;;
    *) echo "unknown variant $variant (see the header of $0)"; exit 2 ;;
  esac
done
[ "$failures" -eq 0 ]
