#!/usr/bin/env bash
# Installs the Debian packages posicast needs, only those that are missing.
# Idempotent and silent when everything is present. Usage: scripts/install-deps.sh [extra packages...]
set -euo pipefail
pkgs=(cmake ninja-build g++ make libcli11-dev nlohmann-json3-dev libfmt-dev libfast-float-dev
      libgtest-dev libgmock-dev libbenchmark-dev libeigen3-dev pkg-config python3-dev pybind11-dev python3-pytest python3-numpy python3-matplotlib "$@")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
