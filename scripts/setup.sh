#!/usr/bin/env bash
# Installs every Debian package rmpbench needs to build, test and plot. Idempotent.
set -euo pipefail
PKGS=(build-essential cmake ninja-build pkg-config clang-format
      clang
      libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libfcl-dev libccd-dev
      libompl-dev ompl-demos libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
      nlohmann-json3-dev libcli11-dev libosmesa6-dev libpng-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      python3-numpy python3-matplotlib ccache zlib1g-dev
      munge slurm-client slurmctld slurmd)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
