#!/usr/bin/env bash
# Installs everything polygran needs from Debian 12's packages. Idempotent:
# packages already present are not touched, and apt-get runs only if one is
# missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libvtk9-dev libopenmpi-dev        # Debian's VTK CMake package needs MPI::MPI_C
  libosmesa6-dev                    # off-screen rendering (vis/)
  libgtest-dev googletest libbenchmark-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev zlib1g-dev
  fonts-dejavu-core
  ffmpeg                            # mp4 of a run (vis/animation)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=""
[ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -q
$sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
