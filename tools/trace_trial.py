"""Trace one trial frame by frame: what the engine plays against what the simulator says happened.

    .venv/bin/python tools/trace_trial.py --scenario front --randomize demo --seed 7000 \
        --first-motion front_slow --every 10 --seconds 5 --self-contacts

Each printed line (every --every frames) holds the time, the motion and keyframe (and a running
wait), the true torso pitch [deg], the torso height [m], the links touching the ground, the
measured / requested angle [deg] of each joint in --joints, and with --self-contacts the robot's
links that touch each other with their normal force [N] (an arm pressed on a leg). This is how
the traces in docs/methods.md ("front_slow on hot knees" and its neighbours) were read; it is a
diagnosis and changes nothing in the trial (the same seed gives the same trial as `nao-getup run`).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

DEFAULT_JOINTS = ("LShoulderPitch", "RShoulderPitch", "LHipPitch", "RHipPitch", "LKneePitch", "RKneePitch",
                  "LAnklePitch", "RAnklePitch")


def line(frame, status, truth, joints, index, self_contacts=None) -> str:
    """One trace line from a frame, the engine's status and the simulator's truth of that frame."""
    where = f"{status.motion}:{status.keyframe_name}" if status.motion else status.state
    wait = f" wait[{status.waiting_for}]" if status.waiting_for else ""
    ground = ",".join(sorted(set(truth.contact_links)))
    angles = " ".join(f"{j}={math.degrees(frame.q[index[j]]):.0f}/{math.degrees(frame.q_request[index[j]]):.0f}"
                      for j in joints)
    out = (f"{truth.time:5.2f} {where}{wait} pitch={math.degrees(truth.torso_pitch):6.1f} "
           f"z={float(truth.torso_position[2]):.3f} ground={ground} | {angles}")
    if self_contacts is not None:
        out += " | self " + (" ".join(f"{a}-{b}:{f:.0f}N" for a, b, f in self_contacts) or "-")
    return out


def self_contacts(sim) -> list[tuple[str, str, float]]:
    """The robot's own links in contact, with the summed normal force per pair [N]."""
    names = {i: n for n, i in sim.link_index.items()}
    force: dict[tuple[str, str], float] = {}
    for p in sim.client.getContactPoints(bodyA=sim.robot, bodyB=sim.robot):
        pair = tuple(sorted((names.get(p[3], str(p[3])), names.get(p[4], str(p[4])))))
        force[pair] = force.get(pair, 0.0) + float(p[9])
    return [(a, b, f) for (a, b), f in sorted(force.items()) if f > 0.5]


def main(argv: list[str] | None = None) -> int:
    from getup_core.joints import INDEX
    from services.engine_setup import EngineOptions, load_engine
    from services.loop import trial_loop
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="front")
    ap.add_argument("--randomize", default="lab")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--first-motion", default=None)
    ap.add_argument("--motions", default=None, metavar="DIR", help="another motion set than motions/")
    ap.add_argument("--every", type=int, default=10, help="print every N frames (10 ms each)")
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--joints", default=",".join(DEFAULT_JOINTS), help="comma-separated joint names")
    ap.add_argument("--self-contacts", action="store_true")
    a = ap.parse_args(argv)
    joints = [j for j in a.joints.split(",") if j]
    bad = [j for j in joints if j not in INDEX]
    if bad:
        print(f"trace_trial: unknown joint(s) {', '.join(bad)} in --joints", file=sys.stderr)
        return 2
    if a.every < 1 or not (a.seconds > 0 and math.isfinite(a.seconds)):
        print("trace_trial: --every must be >= 1 and --seconds a positive number", file=sys.stderr)
        return 2
    try:
        engine = load_engine(EngineOptions(first_motion=a.first_motion, motions_dir=a.motions))
        spec = TrialSpec(scenario=a.scenario, seed=a.seed, profile=a.randomize)
        spec.validate()
    except (ValueError, KeyError, OSError) as e:
        print(f"trace_trial: {e}", file=sys.stderr)
        return 2
    robot = SimRobot()

    def observe(k, frame, req, status, truth) -> bool:
        if k % a.every == 0:
            sc = self_contacts(robot.sim) if a.self_contacts else None
            print(line(frame, status, truth, joints, INDEX, sc), flush=True)
        return False

    try:
        trial_loop(robot, spec, engine.step, int(round(a.seconds / 0.01)), observe)
    finally:
        robot.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
