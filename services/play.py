"""`nao-getup play`: back-to-back get-ups on one robot, so a hot robot comes from use.

One simulated NAO, one controller, in lockstep: the robot starts lying, gets up, stands for
`stand_s`, is pushed over (alternately from behind and from the front, the 4 N s push of the
fall scenarios), gets up again, and so on. Heat persists between the get-ups: it is the same
robot. After each get-up the reported temperature of every leg joint is printed, with the
judge's verdict on the attempts (ground truth, never the controller's opinion).

Between a stand and the next fall the robot may also "walk" for `walk_s`: the simulator has no
walking engine, so only the motors' thermal model advances, with the walking-like currents of
WALK_CURRENT_A in the leg motors (limited by the firmware's heat limit, which cuts the current a
hot motor may draw); the pose and everything else wait. That is how a game heats a NAO.

`campaign` plays several robots (seeds seed, seed+1, ...) and pools their attempts by how hot the
legs were when each get-up began (the hottest reported knee or ankle pitch): the thesis's two-day
demo, where the heat came from play, per attempt (its 91.4 %), band by band.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from getup_core.joints import INDEX
from getup_core.failures import AttemptFrames
from getup_core.judging import Judge, JudgeConfig
from getup_core.messages import FRAME_SECONDS, JointRequest

from .runner import load_engine
from .sim import scenarios as S
from .sim.factory import TrialSpec, build
from .sim.world import Push

LEG_JOINTS = ("LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
              "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll")
PUSH_IMPULSE = S.FALL_PUSH_IMPULSE
# Walking-like RMS currents [A] in the leg motors (assumption, docs/robot-model.md): B-Human see
# over 1 A in a standing robot's legs, Berlin United over 0.3 A heating them; walking loads the
# knees and ankle pitches most (a stance leg carries the body), the hips less.
WALK_CURRENT_A = {"KneePitch": 0.6, "AnklePitch": 0.6, "HipPitch": 0.4, "AnkleRoll": 0.3, "HipRoll": 0.3,
                  "HipYawPitch": 0.2}
MAX_GETUP_S = 30.0  # per get-up: the judge decides sooner


@dataclass
class GetUpRecord:
    index: int
    start_s: float  # sim time the get-up's fall began (or the trial)
    stood: bool
    attempts: list[dict]
    temperatures: dict[str, int]  # reported, after the get-up and its stand
    start_temperatures: dict[str, int]  # reported, when the get-up's fall began

    def to_dict(self) -> dict:
        return {"index": self.index, "start_s": round(self.start_s, 2), "stood": self.stood,
                "attempts": self.attempts, "temperatures_C": self.temperatures,
                "start_temperatures_C": self.start_temperatures}

    @classmethod
    def from_dict(cls, d: dict) -> "GetUpRecord":
        """A record back from a `play` JSON (to re-pool a campaign)."""
        return cls(d["index"], d["start_s"], d["stood"], d["attempts"], d["temperatures_C"], d["start_temperatures_C"])


def reported_leg_temperatures(sim) -> dict[str, int]:
    """The leg joints' temperatures as the firmware reports them (whole degrees)."""
    return {name: int(round(float(sim.act.temperature[INDEX[name]]))) for name in LEG_JOINTS}


def walk_heat(sim, seconds: float, dt: float = 0.1) -> None:
    """Advance the leg motors' heat by `seconds` of walking-like load (WALK_CURRENT_A), thermal model only."""
    from getup_core.joints import MOTORS
    from .sim.thermal import heat_limit

    th = sim.act.thermal
    amps = np.zeros(len(MOTORS))
    for i, name in enumerate(MOTORS):
        for base, a in WALK_CURRENT_A.items():
            if name.endswith(base):
                amps[i] = a
    per_amp = sim.act.strength * sim.params.effort / sim.params.motors.i_stall  # N m per A
    for _ in range(int(round(seconds / dt))):
        limit = heat_limit(th.reported) * sim.params.motors.i_stall
        tq = np.minimum(amps, limit) * per_amp
        th.step(tq * tq, dt)


def play(getups: int, seed: int = 0, profile: str = "none", scenario: str = "back", stand_s: float = 2.0,
         walk_s: float = 0.0, progress=None) -> list[GetUpRecord]:
    """Run `getups` back-to-back get-ups on one robot; `progress(record)` is called after each."""
    engine = load_engine()
    sim, start, _ = build(TrialSpec(scenario=scenario, seed=seed, profile=profile))
    sc = S.get(scenario)
    out: list[GetUpRecord] = []
    try:
        frame = sim.step(JointRequest(start.pose, sc.hold))
        begin = "falling" if sc.is_fall else "lying"
        push_from = "back"
        for index in range(1, getups + 1):
            t0 = sim.time
            start_temps = reported_leg_temperatures(sim)
            judge = Judge(JudgeConfig(), start=begin)
            frames = AttemptFrames()
            while not judge.done and sim.time - t0 < MAX_GETUP_S:
                req, status = engine.step(frame)
                frame = sim.step(req)
                gt = sim.ground_truth(with_com=False)
                judge.step(gt, status)
                frames.add(gt, frame, req, status)
            judge.finish()
            outcomes = frames.name(judge.outcomes())  # the failure mode from each attempt's frames, as in a campaign
            if not judge.success:
                S.stand_in_place(sim)  # what a referee does with a robot that could not get up
            # stand for stand_s, then the next fall
            for _ in range(int(round(max(stand_s, 1.0) / FRAME_SECONDS))):
                req, status = engine.step(frame)
                frame = sim.step(req)
            if walk_s > 0:
                walk_heat(sim, walk_s)
            rec = GetUpRecord(index, t0, judge.success, outcomes, reported_leg_temperatures(sim), start_temps)
            out.append(rec)
            if progress is not None:
                progress(rec)
            sim.cfg.world.pushes.append(Push(sim.time + FRAME_SECONDS, push_from, impulse=PUSH_IMPULSE))
            push_from = "front" if push_from == "back" else "back"
            begin = "falling"
        return out
    finally:
        sim.close()


def summary(records: list[GetUpRecord]) -> dict:
    """Heat per get-up (knees and ankles, reported) and how the get-ups went."""
    knees = [np.mean([r.temperatures[j] for j in ("LKneePitch", "RKneePitch")]) for r in records]
    ankles = [np.mean([r.temperatures[j] for j in ("LAnklePitch", "RAnklePitch")]) for r in records]
    n = len(records)
    attempts = [a for r in records for a in r.attempts]
    return {"getups": n, "stood": sum(r.stood for r in records),
            "attempts": len(attempts), "attempts_stood": sum(a["outcome"] == "stood" for a in attempts),
            "knee_C": {"first": float(knees[0]), "last": float(knees[-1])} if n else None,
            "ankle_C": {"first": float(ankles[0]), "last": float(ankles[-1])} if n else None,
            "knee_rise_per_getup_K": round(float((knees[-1] - knees[0]) / max(1, n - 1)), 2) if n else None,
            "ankle_rise_per_getup_K": round(float((ankles[-1] - ankles[0]) / max(1, n - 1)), 2) if n else None}


HOT_JOINTS = ("LKneePitch", "RKneePitch", "LAnklePitch", "RAnklePitch")
# bands of the hottest knee or ankle pitch at a get-up's start [C]: the firmware derates from 70 C
# (stiffness 0.7 at 90, 0.5 at 110, 0 at 120: services/sim/thermal.py); the thesis's demo ran
# "over 100 C most of the time"; at 114 C it allows 0.3
BANDS_C = (70, 90, 100, 110, 114)


def hottest(r: GetUpRecord) -> int:
    """The hottest knee or ankle pitch when the get-up's fall began: what decides its band."""
    return max(r.start_temperatures[j] for j in HOT_JOINTS)


def band_name(t: float) -> str:
    """The band a temperature falls in, e.g. '<70', '90-100', '>=114'."""
    if t < BANDS_C[0]:
        return f"<{BANDS_C[0]}"
    for lo, hi in zip(BANDS_C, BANDS_C[1:]):
        if t < hi:
            return f"{lo}-{hi}"
    return f">={BANDS_C[-1]}"


def by_band(records: list[GetUpRecord]) -> dict:
    """Get-ups, first attempts and attempts that stood, per band of the legs' heat at the start."""
    from .evaluate import wilson

    names = [band_name(BANDS_C[0] - 1)] + [band_name(t) for t in BANDS_C]
    out = {n: {"getups": 0, "first_attempts_stood": 0, "attempts": 0, "attempts_stood": 0} for n in names}
    for r in records:
        b = out[band_name(hottest(r))]
        b["getups"] += 1
        b["first_attempts_stood"] += bool(r.attempts) and r.attempts[0]["outcome"] == "stood"
        b["attempts"] += len(r.attempts)
        b["attempts_stood"] += sum(a["outcome"] == "stood" for a in r.attempts)
    for b in out.values():
        b["per_attempt_rate"] = round(b["attempts_stood"] / b["attempts"], 4) if b["attempts"] else None
        b["per_attempt_ci95"] = wilson(b["attempts_stood"], b["attempts"])
    return out


def _one_robot(job: tuple) -> list[GetUpRecord]:
    getups, kwargs = job
    return play(getups, **kwargs)


def campaign(robots: int, getups: int, seed: int = 0, workers: int = 1, progress=None, **kwargs) -> dict:
    """`play` on `robots` robots (seeds seed..seed+robots-1), pooled per attempt and by heat band.

    `progress(seed, records)` is called as each robot finishes. Each robot is played from a fresh
    engine and simulator, so the result does not depend on `workers`. `provenance` holds the
    trial code's fingerprint and the play settings, as a campaign's does."""
    import multiprocessing as mp

    from .evaluate import wilson
    from .provenance import fingerprint

    jobs = [(getups, dict(kwargs, seed=seed + i)) for i in range(robots)]
    if workers <= 1:
        per_robot = _collect(map(_one_robot, jobs), seed, progress)
    else:
        with mp.get_context("spawn").Pool(workers) as pool:
            per_robot = _collect(pool.imap(_one_robot, jobs), seed, progress)
    pooled = [r for recs in per_robot for r in recs]
    bands = by_band(pooled)
    total = {k: sum(b[k] for b in bands.values()) for k in ("getups", "first_attempts_stood", "attempts", "attempts_stood")}
    hot = [hottest(r) for r in pooled]
    return {"robots": robots, "getups_per_robot": getups, "seed": seed,
            "provenance": {"code": fingerprint(), "play": dict(kwargs, robots=robots, getups=getups, seed=seed)},
            "getups": total["getups"], "stood": sum(r.stood for r in pooled),
            "first_attempts_stood": total["first_attempts_stood"],
            "attempts": total["attempts"], "attempts_stood": total["attempts_stood"],
            "per_attempt_rate": round(total["attempts_stood"] / total["attempts"], 4) if total["attempts"] else None,
            "per_attempt_ci95": wilson(total["attempts_stood"], total["attempts"]),
            "share_of_getups_started_over_70C": round(sum(t >= 70 for t in hot) / len(hot), 3) if hot else None,
            "share_of_getups_started_over_100C": round(sum(t >= 100 for t in hot) / len(hot), 3) if hot else None,
            "by_band": bands,
            "per_robot": {str(seed + i): {"summary": summary(recs), "getups": [r.to_dict() for r in recs]}
                          for i, recs in enumerate(per_robot)}}


def _collect(results, seed: int, progress) -> list[list[GetUpRecord]]:
    out = []
    for i, recs in enumerate(results):
        out.append(recs)
        if progress is not None:
            progress(seed + i, recs)
    return out


def format_campaign(out: dict) -> str:
    """The campaign as a markdown table by heat band, with the pooled figures above it."""
    lines = [f"{out['robots']} robots x {out['getups_per_robot']} get-ups from seed {out['seed']}: stood "
             f"{out['stood']}/{out['getups']}, first attempts {out['first_attempts_stood']}/{out['getups']}, per attempt "
             f"{out['attempts_stood']}/{out['attempts']} ({out['per_attempt_rate']}, {out['per_attempt_ci95']}); "
             f"get-ups begun at 70 C or more {out['share_of_getups_started_over_70C']}, at 100 C or more "
             f"{out['share_of_getups_started_over_100C']}",
             "", "| hottest knee / ankle pitch at the fall [C] | get-ups | first attempts stood | per attempt |",
             "|---|---|---|---|"]
    for name, b in out["by_band"].items():
        rate = f"{b['attempts_stood']}/{b['attempts']} ({b['per_attempt_rate']}, {b['per_attempt_ci95']})" if b["attempts"] else "-"
        lines.append(f"| {name} | {b['getups']} | {b['first_attempts_stood']} | {rate} |")
    return "\n".join(lines) + "\n"
