"""`make demo`: the main job on an embedded default.

The distributed system as separate processes on this machine (`nao-getup up`): a Zenoh router,
two NAOs (one lying on its front, one on its back) in a simulator process each, one controller
per robot, the supervisor under the current league rules and the monitor, all peers on loopback
with multicast scouting off. Robots that stood are pushed over again after 5-12 s. After about
60 s it stops, prints every robot's falls, get-ups, successes and times (judged from the
simulator's ground truth by the supervisor, never by the controllers), the loop latency and late
frames, and draws figure 6.1 of the first get-up from the MCAP recording.

`--in-process`: the old single-process demo (one pushed robot, simulator and controller in
lockstep in one process).
"""
from __future__ import annotations

import json
from pathlib import Path

OUT = Path("out/demo")


# The simulator service runs any number of robots in one process; the demo starts two of them, one
# robot each: Bullet holds the GIL while it steps, so one process steps the robots one after the
# other on one core, and a robot's answer waits while the other robot's physics runs. Two
# processes use both cores (measured against one: docs/services.md, "Several simulator
# processes, measured").
DEMO_SIM_PROCESSES = 2


def main(args=None) -> int:
    if args is not None and getattr(args, "in_process", False):
        return in_process()
    from services import recording, up

    seconds = getattr(args, "seconds", 60.0) if args is not None else 60.0
    print("demo: two simulated NAO V5 (5.3 kg, 25 motors, 30-40 ms joint lag, real torque limits) lie on the")
    print("      floor; simulator, controllers, supervisor (spl2024 rules) and monitor run as separate")
    print(f"      processes over Zenoh on loopback for {seconds:g} s; robots that stood are pushed over again;")
    print("      one simulator process per robot, so that the two robots' physics can run on two cores")
    system = up.build(2, OUT, falls="random", rules="spl2024", monitor=True, record=True, sim_processes=DEMO_SIM_PROCESSES,
                      rt_priority=up.DEFAULT_RT_PRIORITY)
    summary = up.run(system, seconds)
    (OUT / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    print()
    for line in up.report(summary):
        print(f"demo: {line}")
    ok = all(r["successes"] >= 1 for r in summary["robots"].values())
    if summary.get("recording"):
        try:
            png, robot, ep = recording.plot(summary["recording"], OUT / "fig61.png")
            print(f"demo: recording {summary['recording']} ({up.RECORDING_HINT}); figure 6.1 of {robot}: {png}")
        except ValueError as e:
            print(f"demo: no figure: {e}")
    print(f"demo: summary {OUT / 'summary.json'}, logs in {OUT}/")
    if not summary["robots"]:
        print("demo: the supervisor reported no robots")
        return 1
    return 0 if ok else 1


def in_process() -> int:
    from services.runner import Trace, run_trial
    from services.sim.factory import TrialSpec

    print("demo: a standing NAO V5 is pushed in the back at t=0.3 s; simulator and controller in one process")
    trace = Trace()
    r = run_trial(TrialSpec(scenario="fall-front", seed=0), trace=trace)
    prev = None
    for t, state, motion in zip(trace.t, trace.state, trace.motion):
        if (state, motion) != prev:
            print(f"  t={t:5.2f}s  {state:11s} {motion or ''}")
        prev = (state, motion)
    f = r["final"]
    print(f"demo: ground truth: {'STANDING' if r['success'] else 'NOT standing'} - torso {f['height_m']:.3f} m high, "
          f"pitch {f['pitch_deg']:+.1f} deg, touching {', '.join(f['contact_links'])}")
    print("demo: attempts judged by ground truth: " + ", ".join(
        f"{a['motion']} {a['outcome']}" + (f" ({a['failure_class']})" if a.get("failure_class") else "")
        for a in r["attempt_outcomes"]))
    return 0 if r["success"] else 1
