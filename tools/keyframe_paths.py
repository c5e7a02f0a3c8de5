"""Which of a front get-up's optional keyframes each first attempt played, and how each path ended:
where a campaign's failed first attempts come from (docs/methods.md, "The dr front by path").

    nao-getup evaluate --scenario front --randomize dr --seed 7200 --trials 200 --json c.json
    .venv/bin/python tools/keyframe_paths.py c.json [--workers 2] [--seeds]

The campaign JSON gives its trial spec and engine options (its provenance) and each seed's judged
first-attempt outcome (ground truth); the tool replays each first attempt with them (the project is
deterministic: the same seed is the same trial, as the campaign ran it) up to its end and records the keyframes it began,
with the time, the fused torso pitch [deg] and its rate [deg/s] at each start. It prints, per path
(the optional keyframes in the order played), how many first attempts stood and how many failed;
`--seeds` adds one line per failed seed with its path and the pitch and rate where ReduceVel_9 and
Sit_10 began.
"""
from __future__ import annotations

import argparse
import collections
import json
import math
import multiprocessing as mp
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from getup_core.keyframes import Block  # noqa: E402
from services import motion_loader  # noqa: E402
from services.engine_setup import EngineOptions, load_engine  # noqa: E402
from services.loop import trial_loop  # noqa: E402
from services.robot import SimRobot  # noqa: E402
from services.sim.factory import TrialSpec  # noqa: E402

MAX_FRAMES = 800  # 8 s: every first attempt of the front get-ups ends before


def starts(spec: dict, options: dict) -> dict[tuple[str, str], tuple[float, float, float]]:
    """(motion, keyframe) -> (time, fused pitch, pitch rate) where the first attempt began it, in
    the order begun."""
    engine = load_engine(EngineOptions(**{**options, "ablate": tuple(options.get("ablate", ()))}))
    robot = SimRobot()
    out: dict[tuple[str, str], tuple[float, float, float]] = {}

    def observe(k, frame, req, status, gt):
        if status.attempt > 1:
            return True
        n = (status.motion.split(" ")[0], status.keyframe_name) if status.motion else None
        if status.state == "getting_up" and n and n[1] and n not in out:
            out[n] = (round(gt.time, 2), round(math.degrees(frame.torso_pitch), 1), round(math.degrees(frame.gyro[1]), 1))
        return False
    try:
        trial_loop(robot, TrialSpec(**spec), engine.step, MAX_FRAMES, observe)
    finally:
        robot.close()
    return out


def optional_keyframes(motions) -> set[tuple[str, str]]:
    """(motion, keyframe) for every keyframe inside an optional block (any branch): the path's
    steps, read from the motion files rather than listed here (names repeat across motions)."""
    def walk(items, inside):
        for it in items:
            if isinstance(it, Block):
                for br in it.branches:
                    yield from walk(br.items, True)
            elif inside:
                yield it.name
    return {(name, n) for name, m in motions.items() for n in walk(m.items, False)}


def _one(args):
    spec, options = args
    return starts(spec, options)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("campaign", help="campaign JSON written by nao-getup evaluate --json")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seeds", action="store_true", help="one line per failed first attempt")
    a = ap.parse_args(argv)
    try:
        d = json.loads(Path(a.campaign).read_text(encoding="utf-8"))
        spec, options = d["provenance"]["spec"], d["provenance"]["options"]
        rows = [({**spec, "seed": int(r["seed"])}, bool(r["first_attempt_success"]), int(r["seed"])) for r in d["results"]]
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"{a.campaign}: not a campaign JSON with provenance and results[].first_attempt_success ({e})", file=sys.stderr)
        return 2
    optional = optional_keyframes(motion_loader.load_dir(options.get("motions_dir") or motion_loader.MOTIONS_DIR))  # as written
    with mp.get_context("spawn").Pool(a.workers) as pool:
        paths = pool.map(_one, [(s, options) for s, _, _ in rows])
    count: collections.Counter = collections.Counter()
    for (_, ok, _), kf in zip(rows, paths):
        count[(tuple(n for mn, n in kf if (mn, n) in optional), ok)] += 1
    print(f"{a.campaign}: {len(rows)} first attempts by path (optional keyframes played): stood / failed")
    # most first attempts first; ties by the path itself (a set's order changes with the hash seed)
    for path in sorted({p for p, _ in count}, key=lambda p: (-(count[(p, True)] + count[(p, False)]), p)):
        print(f"  {' > '.join(path) or '(none)'}: {count[(path, True)]} / {count[(path, False)]}")
    if a.seeds:
        for (_, ok, seed), kf in zip(rows, paths):
            if not ok:
                path = " > ".join(n for mn, n in kf if (mn, n) in optional) or "(none)"
                at = {n: v for (_, n), v in reversed(list(kf.items()))}  # a name's first start
                print(f"  seed {seed} failed: {path}; ReduceVel_9 {at.get('ReduceVel_9', '-')}, Sit_10 {at.get('Sit_10', '-')}"
                      " (time, pitch, rate)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
