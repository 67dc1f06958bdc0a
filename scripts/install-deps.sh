#!/bin/sh
# Installs what building and testing Lancer needs on Debian 12, with apt-get (as root, or
# through sudo). Packages already present are left alone, so a ready machine needs no network.
set -eu
packages="g++ cmake ninja-build make pkg-config libpng-dev libgtest-dev libgmock-dev libbenchmark-dev"
# CI's extra tools: clang and its fuzzer runtime, clang-format.
if [ "${LANCER_WITH_FUZZ:-0}" = 1 ]; then packages="$packages clang libclang-rt-14-dev clang-format"; fi
missing=""
for package in $packages; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing="$missing $package"
done
[ -z "$missing" ] && exit 0
echo "installing:$missing"
if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing
