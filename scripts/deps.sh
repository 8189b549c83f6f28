#!/usr/bin/env bash
# Install the Debian packages the build needs, only those that are missing.
# ODE (libode-dev, double precision) is bound by ode-sys through pkg-config;
# bindgen needs libclang; the PNG figures need fontconfig and a font; the
# Python bindings' tests need python3 with venv (pip, maturin, numpy and
# pytest then come from PyPI into .venv-test/).
set -euo pipefail
pkgs=(libode-dev libclang-dev pkg-config libfontconfig1-dev fonts-dejavu-core python3 python3-venv)
missing=()
for p in "${pkgs[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "deps: installing ${missing[*]}" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
