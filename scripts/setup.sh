#!/usr/bin/env bash
# Installs millsim's build dependencies (Debian 12 packages) when any is missing, then builds.
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS=(g++ cmake pkg-config libbullet-dev libeigen3-dev libassimp-dev libhdf5-dev
      libgtest-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev gnuplot-nox libfftw3-dev libpng-dev libosmesa6-dev fonts-dejavu-core
      libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
      libsqlite3-dev sqlite3 libopenmpi-dev openmpi-bin libnlopt-dev libboost-dev  # sweeps: catalogue, MPI, surrogate search, Sobol
      chromium  # headless: tests/test_diagnose_report.cpp renders the diagnosis report
      python3-paraview)  # ParaView's XDMF reader for tests/test_xdmf.cpp (python3-vtk9 has none)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
