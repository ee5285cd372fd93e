#!/usr/bin/env bash
# Installs the Debian 12 packages cairn needs, if they are missing. Run as root (or with sudo).
set -euo pipefail
packages=(build-essential cmake git ccache python3
          libdeal.ii-dev libeigen3-dev petsc-dev libopenmpi-dev openmpi-bin libgtest-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all packages present"
  exit 0
fi
echo "setup.sh: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
