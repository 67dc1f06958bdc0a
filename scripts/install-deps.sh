#!/bin/sh
# Installs what Lancer needs on Debian 12, with apt-get (as root, or through sudo). Packages
# already present are left alone, so a ready machine needs no network.
#   scripts/install-deps.sh          what building and rendering needs (the README's first command)
#   scripts/install-deps.sh --test   also what the test suite and the benchmarks need (make test)
# LANCER_WITH_FUZZ=1 adds CI's extra tools: clang and its sanitizer and fuzzer runtimes (the asan
# and fuzz presets build with clang), clang-format.
set -eu
# Building and rendering (Open MPI: renders spread over ranks by mpirun).
packages="g++ cmake ninja-build make pkg-config libpng-dev zlib1g-dev libcpp-httplib-dev nlohmann-json3-dev libopenmpi-dev openmpi-bin libtinyobjloader-dev"
# The test suite, the micro-benchmarks, and the real clients the tests drive (ffmpeg: --video).
test_packages="libgtest-dev libgmock-dev libbenchmark-dev chromium neovim nodejs ffmpeg"
# npm comes with some builds of nodejs; Debian's is a package of its own.
command -v npm >/dev/null 2>&1 || test_packages="$test_packages npm"
with_tests=0
for argument in "$@"; do
  case "$argument" in
    --test) with_tests=1 ;;
    *) echo "usage: $0 [--test]" >&2; exit 2 ;;
  esac
done
if [ "$with_tests" = 1 ]; then packages="$packages $test_packages"; fi
if [ "${LANCER_WITH_FUZZ:-0}" = 1 ]; then packages="$packages clang libclang-rt-14-dev clang-format"; fi
missing=""
for package in $packages; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing="$missing $package"
done
if [ -n "$missing" ]; then
  echo "installing:$missing"
  if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
  # Through sudo too, apt and debconf must see a non-interactive front end; -qq and no pty
  # keep the output to errors.
  $sudo env DEBIAN_FRONTEND=noninteractive DEBCONF_NOWARNINGS=yes apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive DEBCONF_NOWARNINGS=yes \
    apt-get install -y -qq -o Dpkg::Use-Pty=0 --no-install-recommends $missing >/dev/null
fi
# The browser and grammar tests' tooling from npm, pinned by tests/node/package-lock.json.
if [ "$with_tests" = 1 ] && [ ! -d "$(dirname "$0")/../tests/node/node_modules" ]; then
  (cd "$(dirname "$0")/../tests/node" && npm ci --no-audit --no-fund --loglevel=error)
fi
