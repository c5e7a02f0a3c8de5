#!/usr/bin/env bash
# Instructions per 10 ms frame of the back get-up in lockstep (simulator + controller, the loop of
# `nao-getup bench sim`), counted by valgrind's callgrind: a figure this VM's noisy neighbours
# cannot move, for comparing two versions of the code (run it in each checkout). Needs valgrind (not installed by the Makefile) and .venv.
# Usage: tools/instructions_per_frame.sh [FROM_FRAME TO_FRAME]   (default 50 250)
set -euo pipefail
export PYTHONHASHSEED=0  # the same dict and set orders in every run
cd "$(dirname "$0")/.."
from=${1:-50}; to=${2:-250}
command -v valgrind >/dev/null || { echo "instructions_per_frame: valgrind is not installed" >&2; exit 2; }
run() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null .venv/bin/python -c \
    "import sys; from services.bench import _getup_lockstep; _getup_lockstep('back', 0, int(sys.argv[1]) * 0.01)" \
    "$1" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
run "$from" > /dev/null  # compiles and caches numba's kernels first, so both counts below reuse them
a=$(run "$from"); b=$(run "$to")
echo "instructions per frame (back get-up, frames $from-$to): $(( (b - a) / (to - from) ))"
