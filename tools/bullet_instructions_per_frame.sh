#!/usr/bin/env bash
# Bullet's work per 10 ms frame (instructions inside stepSimulation and joint resets, counted by
# valgrind's callgrind) over four whole get-ups in lockstep (back and front, seeds 0 and 1, 6 s
# each), the settling before them excluded. Unlike tools/instructions_per_frame.sh (one window of
# one get-up, Python included), this compares versions whose physics differ: a changed trajectory
# moves a single window's count by several percent. Also prints the HipYawPitch gear residual.
# Needs valgrind (not installed by the Makefile) and .venv; about 4 minutes.
set -euo pipefail
export PYTHONHASHSEED=0
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "bullet_instructions_per_frame: valgrind is not installed" >&2; exit 2; }
code='
import sys
import numpy as np
from services.bench import _Probe, _getup_lockstep
seconds = float(sys.argv[1])
probe = _Probe()
for seed in (0, 1):
    for scenario in ("back", "front"):
        _getup_lockstep(scenario, seed, seconds, probe)
if probe.gaps:
    g = np.array(probe.gaps)
    print(f"gear residual p50 {np.percentile(g, 50):.2f} p95 {np.percentile(g, 95):.2f} max {g.max():.2f} deg, "
          f"boosted {probe.boosted / probe.steps:.1%} of the physics steps")
'
run() {
  valgrind --tool=callgrind --collect-atstart=no --toggle-collect=pybullet_stepSimulation \
    --toggle-collect=pybullet_resetJointStatesMultiDof --callgrind-out-file=/dev/null .venv/bin/python -c "$code" "$1" 2>&1
}
a=$(run 0 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
out=$(run 6)
b=$(echo "$out" | sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
echo "Bullet instructions per frame (4 get-ups, 2400 frames): $(( (b - a) / 2400 ))"
echo "$out" | grep "gear residual"
