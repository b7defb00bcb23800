#!/usr/bin/env bash
# grainbond's LAMMPS runner: the same lattice as `cargo xtask bench`, stepped by LAMMPS
# (GRANULAR + BPM packages), for a throughput figure beside grainbond's.
#
#   benches/lammps/run.sh NX NY NZ BONDED STEPS [NP]
#     NX NY NZ  lattice counts (46 46 47 is about 1e5 spheres)
#     BONDED    1: every nearest-neighbour pair carries a bpm/rotational bond; 0: no bonds
#     STEPS     time steps to run
#     NP        MPI ranks (default 1)
#
# The first run installs LAMMPS 22Jul2025 (PyPI `lammps[mpi]==2025.7.22.4.0`) into a virtual
# environment, `$LAMMPS_VENV` or by default ~/.cache/grainbond-peers/lammps-venv, and later
# runs reuse it. The last lines printed are
#   lammps N=<atoms> steps=<steps> loop=<seconds>s particle-steps/s=<rate>
# (what xtask/src/lammps.rs reads; the loop time excludes setup) and LAMMPS's timing breakdown.
set -euo pipefail

script_dir=$(cd "$(dirname "$0")" && pwd)
venv=${LAMMPS_VENV:-$HOME/.cache/grainbond-peers/lammps-venv}

if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q "lammps[mpi]==2025.7.22.4.0"
fi
export LD_LIBRARY_PATH="$venv/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# The wheel ships the `lmp` executable beside the Python module.
lmp=$("$venv/bin/python" -c 'import os, lammps; print(os.path.join(os.path.dirname(lammps.__file__), "lmp"))')

nx=${1:-46}
ny=${2:-46}
nz=${3:-47}
bonded=${4:-1}
steps=${5:-1000}
ranks=${6:-1}

log=$(mktemp)
trap 'rm -f "$log"' EXIT
lmp_args=(-in "$script_dir/lattice.in" -log "$log" -screen none
  -var nx "$nx" -var ny "$ny" -var nz "$nz" -var bonded "$bonded" -var nsteps "$steps")
if [ "$ranks" -gt 1 ]; then
  OMP_NUM_THREADS=1 "$venv/bin/mpirun" -np "$ranks" "$lmp" "${lmp_args[@]}"
else
  OMP_NUM_THREADS=1 "$lmp" "${lmp_args[@]}"
fi

# "Loop time of T on P procs for S steps with N atoms": T is field 4, N field 12.
atoms=$(awk '/^Loop time/ { print $12 }' "$log")
loop=$(awk '/^Loop time/ { print $4 }' "$log")
if [ -z "$atoms" ] || [ -z "$loop" ]; then
  echo "run.sh: no 'Loop time' line in the LAMMPS log" >&2
  cat "$log" >&2
  exit 1
fi
awk -v n="$atoms" -v s="$steps" -v t="$loop" \
  'BEGIN { printf "lammps N=%d steps=%d loop=%.3fs particle-steps/s=%.4g\n", n, s, t, n * s / t }'
grep -E '^(Pair|Bond|Neigh|Comm|Modify|Other) ' "$log" || true
