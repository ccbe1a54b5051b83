#!/usr/bin/env bash
# Installs what coop needs from Debian's archive, when it is missing (idempotent; runs
# `apt-get update` once, only when something has to be installed). Needs root or sudo.
set -euo pipefail

packages=(build-essential cmake git ccache pkg-config
  libsimbody-dev libeigen3-dev libboost-dev catch2 libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev gnuplot-nox libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest doxygen
  slurm-wlm munge parallel clang-14 libfuzzer-14-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "coop setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi
