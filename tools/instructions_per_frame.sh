#!/usr/bin/env bash
# Work per 10 ms frame, counted by valgrind's callgrind: a figure this VM's noisy neighbours cannot
# move, for comparing two versions of the code (run it in each checkout). Needs valgrind (not
# installed by the Makefile) and .venv.
#
#   tools/instructions_per_frame.sh [FROM_FRAME TO_FRAME]   (default 50 250; about 3 minutes)
#     all instructions (simulator and controller, the loop of `nao-getup bench sim`) in one window
#     of the back get-up. For versions with the same physics: a changed trajectory moves one
#     window's count by several percent.
#   tools/instructions_per_frame.sh --bullet                  (about 4 minutes)
#     Bullet's work only (inside stepSimulation and joint resets) over four whole get-ups (back and
#     front, seeds 0 and 1, 6 s each), the settling before them excluded; also prints the
#     HipYawPitch gear residual. For versions whose physics differ.
set -euo pipefail
export PYTHONHASHSEED=0  # the same dict and set orders in every run
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "instructions_per_frame: valgrind is not installed" >&2; exit 2; }

count() { sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }

if [[ "${1:-}" == "--bullet" ]]; then
  code='
import sys
import numpy as np
from services.bench import _Probe, _getup_lockstep
probe = _Probe()
for seed in (0, 1):
    for scenario in ("back", "front"):
        _getup_lockstep(scenario, seed, float(sys.argv[1]), probe)
if probe.gaps:
    g = np.array(probe.gaps)
    print(f"gear residual p50 {np.percentile(g, 50):.2f} p95 {np.percentile(g, 95):.2f} max {g.max():.2f} deg, "
          f"boosted {probe.boosted / probe.steps:.1%} of the physics steps")
'
  run() {
    valgrind --tool=callgrind --collect-atstart=no --toggle-collect=pybullet_stepSimulation \
      --toggle-collect=pybullet_resetJointStatesMultiDof --callgrind-out-file=/dev/null \
      .venv/bin/python -c "$code" "$1" 2>&1
  }
  a=$(run 0 | count)
  out=$(run 6)
  b=$(echo "$out" | count)
  echo "Bullet instructions per frame (4 get-ups, 2400 frames): $(( (b - a) / 2400 ))"
  echo "$out" | grep "gear residual"
  exit 0
fi

from=${1:-50}; to=${2:-250}
run() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null .venv/bin/python -c \
    "import sys; from services.bench import _getup_lockstep; _getup_lockstep('back', 0, int(sys.argv[1]) * 0.01)" \
    "$1" 2>&1 | count
}
run "$from" > /dev/null  # compiles and caches numba's kernels first, so both counts below reuse them
a=$(run "$from"); b=$(run "$to")
echo "instructions per frame (back get-up, frames $from-$to): $(( (b - a) / (to - from) ))"
