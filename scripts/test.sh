#!/usr/bin/env bash
# All of snapcap's tests, as a new user runs them:
#  1. installs what the tests run when it is missing, from Debian's packages: gmsh (the
#     solid's gmsh tests run the binary), ParaView with Xvfb (the rendering test draws
#     the revolved cap with pvbatch and reads every .pvd series back with ParaView), and
#     slurm-wlm with munge (the Slurm test starts a one-node cluster);
#  2. the workspace's Rust tests, in release (the numerical tests are slow in debug);
#  3. the Slurm array job: examples/slurm/sweep_array.sh on a one-node Slurm, a task
#     requeued mid-run, the shards merged (tests/slurm/array_job.sh; as root);
#  4. the Python package: `pip install .` into a fresh virtual environment, then pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
missing=()
command -v gmsh >/dev/null 2>&1 || missing+=(gmsh)
command -v pvbatch >/dev/null 2>&1 || missing+=(paraview python3-paraview)
command -v xvfb-run >/dev/null 2>&1 || missing+=(xvfb xauth)
command -v slurmctld >/dev/null 2>&1 || missing+=(slurm-wlm)
command -v munged >/dev/null 2>&1 || missing+=(munge)
if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing Debian's ${missing[*]} (apt-get)" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi
cargo test --release --workspace

# The binary cargo built: in CARGO_TARGET_DIR when that is set (a shared build cache).
target=${CARGO_TARGET_DIR:-$PWD/target}
$SUDO bash tests/slurm/array_job.sh "$target/release/snapcap"

# A fresh environment each run, so that a green run proves `pip install .` from a clone.
venv=target/python-venv
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check ".[test]"
SNAPCAP_BIN="$target/release/snapcap" "$venv/bin/python" -m pytest -q tests/python
