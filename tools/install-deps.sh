#!/usr/bin/env bash
# Installs the Debian 12 packages revsph needs, only those missing.
# Run as root (or with sudo available). Safe to run again.
set -euo pipefail
packages=(g++ cmake make git pybind11-dev python3-pybind11 python3-dev python3-pytest libeigen3-dev libboost-dev libhdf5-dev doctest-dev
          libtomlplusplus-dev libcli11-dev python3 python3-numpy python3-h5py python3-matplotlib python3-scipy libmpfr-dev libgmp-dev
          clang g++-aarch64-linux-gnu qemu-user linux-perf libopenmpi-dev openmpi-bin)
missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_prefix=""
if [ "$(id -u)" -ne 0 ]; then sudo_prefix="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo_prefix apt-get update -qq
$sudo_prefix apt-get install -y -qq --no-install-recommends "${missing[@]}"
