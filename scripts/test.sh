#!/usr/bin/env bash
# All of snapcap's tests, as a new user runs them: installs gmsh (Debian's package) when
# it is missing, since the solid's gmsh tests run the binary, then runs the workspace's
# tests in release (the numerical tests are slow in debug).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v gmsh >/dev/null 2>&1; then
  echo "gmsh not found: installing Debian's gmsh (apt-get)" >&2
  if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq gmsh >/dev/null
fi
cargo test --release --workspace
