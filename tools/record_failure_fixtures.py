"""Record one failed attempt per failure class into tests/data/failures/ (what the classifier's
tests replay). Run from the repository: `python tools/record_failure_fixtures.py`.

Each case is a trial (a scenario, a seed, a profile, sometimes a joint made to fail the way the
class describes) and the class its first failed attempt is recorded for. Searched cases take
seeds from 9000 and record the first attempt that failed with that class. A fixture holds that
attempt's frames as the classifier reads them (getup_core.failures.Record), in float32.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from getup_core.joints import INDEX  # noqa: E402

OUT = ROOT / "tests" / "data" / "failures"


def _record(spec, ablate=(), condition=None, first_motion=None):
    """Run a trial; return (result, the trial's AttemptFrames)."""
    import services.runner as R
    from services.sim import factory

    kept = []
    orig_frames, orig_draw = R.AttemptFrames, factory.draw

    def frames():
        f = orig_frames()
        kept.append(f)
        return f

    def draw(profile, rng, links):
        c = orig_draw(profile, rng, links)
        if condition is not None:
            condition(c)
        return c

    R.AttemptFrames, factory.draw = frames, draw
    try:
        result = R.run_trial(spec, R.EngineOptions(ablate=ablate, first_motion=first_motion))
    finally:
        R.AttemptFrames, factory.draw = orig_frames, orig_draw
    return result, kept[0]


def _window(result, frames, cls=None):
    """The first failed attempt (of class `cls` if given) and its records."""
    a = next(x for x in result["attempt_outcomes"] if x["outcome"] != "stood" and cls in (None, x.get("failure_class")))
    return a, frames.window(a)


def _save(name, expected, spec, a, window):
    OUT.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(
        OUT / f"{name}.npz",
        pitch=np.array([r.pitch for r in window], np.float32), roll=np.array([r.roll for r in window], np.float32),
        height=np.array([r.height for r in window], np.float32),
        contacts=np.array([",".join(sorted(r.contacts)) for r in window]),
        q=np.array([r.q for r in window], np.float32), request=np.array([r.request for r in window], np.float32),
        stiffness=np.array([r.stiffness for r in window], np.float32),
        motion=np.array([r.motion or "" for r in window]), keyframe=np.array([r.keyframe or "" for r in window]),
        outcome=np.array(a["outcome"]), expected=np.array(expected), spec=np.array(json.dumps(spec)))
    print(f"{name}: {expected}, {len(window)} frames, {a['outcome']} ({spec})")


def _blocked(*joints):
    def f(c):
        for j in joints:
            c.stuck_threshold[INDEX[j]] = 0.0
    return f


def _weak(joint, strength):
    def f(c):
        c.strength[INDEX[joint]] = strength
    return f


def main() -> int:
    from services.sim.factory import TrialSpec

    # (name, class, trial, ablate, joint fault, first motion): the pushed robot falls after standing;
    # blocking the upper arm and upper leg that roll it off its side leaves it there; a blocked knee;
    # a weak arm that cannot push (front) or get behind the back in time after a dive (back straight
    # away, the thesis's demo day one)
    forced = [
        ("residual_momentum", "residual_momentum", dict(scenario="back", seed=1000, pushes=((6.2, "back", 6.0),)), (), None, None),
        ("side_not_resolved", "side_not_resolved", dict(scenario="side-right", seed=1000), (),
         _blocked("LShoulderPitch", "LHipPitch"), None),
        ("stuck_joint", "stuck_joint", dict(scenario="back", seed=1000), (), _blocked("RKneePitch"), None),
        ("arm_not_forward", "arm_not_forward", dict(scenario="front", seed=1000), (), _weak("LShoulderPitch", 0.12), None),
        ("arm_caught", "arm_caught", dict(scenario="back-arm-stretched", seed=1000), ("conditions",),
         _weak("LShoulderPitch", 0.4), "back"),
    ]
    for name, expected, kw, ablate, cond, first in forced:
        spec = TrialSpec(**kw)
        result, frames = _record(spec, ablate, cond, first)
        if all(a["outcome"] == "stood" for a in result["attempt_outcomes"]):
            print(f"{name}: the trial did not fail", file=sys.stderr)
            continue
        a, w = _window(result, frames)
        if a.get("failure_class") != expected:
            print(f"{name}: classified {a.get('failure_class')}, not {expected}: not saved", file=sys.stderr)
            continue
        _save(name, expected, {**kw, "ablate": list(ablate), "fault": cond is not None, "first_motion": first}, a, w)
    # searched cases: the first attempt of the class in seeds from 9000 (lab: the calibration's
    # robots with the conditions off; other: a dr front robot that rose in time, with every method)
    searched = [("lab_hip_lag", "hip_lag", "front", "lab", ("conditions",)),
                ("lab_not_risen", "not_risen", "front", "lab", ("conditions",)),
                ("dr_other", "other", "front", "dr", ()),
                ("lab_tipped_back", "tipped_back", "back", "lab", ("conditions",))]
    for name, expected, scenario, profile, ablate in searched:
        for seed in range(9000, 9100):
            spec = TrialSpec(scenario=scenario, seed=seed, profile=profile)
            result, frames = _record(spec, ablate)
            if any(a.get("failure_class") == expected for a in result["attempt_outcomes"]):
                a, w = _window(result, frames, expected)
                _save(name, expected, dict(scenario=scenario, seed=seed, profile=profile, ablate=list(ablate)), a, w)
                break
        else:
            print(f"{name}: no {profile} {scenario} attempt of class {expected} in seeds 9000-9099", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
