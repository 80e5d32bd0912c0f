#!/usr/bin/env bash
# Installs AMB Studio's build and test dependencies from Debian 12 packages.
# dpkg-dev: dpkg-shlibdeps, which finds the Debian package's runtime dependencies (packaging/).
# libopenblas-pthread-dev: OpenBLAS for the identification's dense kernels (engine/ident/blas_kernels.hpp); the pthread
# variant, the one update-alternatives prefers at run time, so that the link-time and run-time BLAS agree.
# libslicot-dev (+ LAPACK, the Fortran runtime): AB13MD, the oracle of the μ tests (tests/engine/test_mu_slicot.cpp).
# Idempotent: packages already present are skipped; apt-get update runs only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache dpkg-dev
  qtbase5-dev libqt5svg5-dev libqwt-qt5-dev
  libeigen3-dev libsundials-dev libosmesa6-dev
  libgtest-dev googletest libbenchmark-dev
  nlohmann-json3-dev libmatio-dev libfftw3-dev libcli11-dev libtbb-dev libboost-dev
  libopenblas-pthread-dev
  libslicot-dev liblapack-dev libgfortran-12-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
