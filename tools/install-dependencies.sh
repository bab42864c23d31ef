#!/usr/bin/env bash
# Installs the Debian 12 packages the module builds with (run as root); does nothing if present.
set -euo pipefail
packages=(cmake g++ make libinsighttoolkit5-dev libcgal-dev libeigen3-dev libfftw3-dev libgtest-dev zlib1g-dev nlohmann-json3-dev doxygen dicom3tools)
installed=$(dpkg-query -W -f='${Status}\n' "${packages[@]}" 2>/dev/null | grep -c 'install ok installed' || true)
if [ "$installed" = "${#packages[@]}" ]; then
  echo "Debian packages already installed"
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${packages[@]}"
