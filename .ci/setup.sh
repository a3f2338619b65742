#!/usr/bin/env bash
# Installs the Debian 12 packages simcar needs to build (libjs-chart.js: Chart.js, inlined into the
# report and envelope pages), when any is missing; with the argument
# `test`, also what the tests need (Debian's chromium for the report page test, clang and its
# libFuzzer runtime for the fuzz run, slurm-wlm and munge for the Slurm job array test, pybind11,
# Python, pytest, NumPy and matplotlib for the Python package and its example, HDF5 and h5py for
# the HDF5 output, doxygen for the API reference and its test).
# Idempotent; run as root (as on a fresh Debian 12 machine) or with sudo available.
set -euo pipefail

packages=(cmake make g++ libeigen3-dev libboost-dev nlohmann-json3-dev libcli11-dev catch2 libbenchmark-dev
          libjs-chart.js)
[[ "${1:-}" == "test" ]] && packages+=(chromium clang libclang-rt-14-dev slurm-wlm munge pybind11-dev python3-dev
                                       python3-pytest python3-numpy python3-matplotlib libhdf5-dev python3-h5py
                                       doxygen)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "simcar setup: installing ${missing[*]}"
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
