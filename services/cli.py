"""The `nao-getup` command line: simulate, run and evaluate get-ups, benchmark, check motions.

Every command exits 0 on success and 2 on bad input, with one line naming the problem.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

from services.up import DEFAULT_RT_PRIORITY  # stdlib only: cheap to import while parsing


class UsageError(Exception):
    """Bad input from the user: reported in one line, exit code 2."""


def _common_world(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--scenario", required=True, help="see `nao-getup scenarios`")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--randomize", default="none", metavar="PROFILE", help="none, lab, demo, dr, stress or naoqi_effort")
    ap.add_argument("--slope-deg", type=float, default=None)
    ap.add_argument("--slope-dir", default=None, help="downhill (head points down the slope) or uphill")
    ap.add_argument("--friction", type=float, default=None)
    ap.add_argument("--step-height", type=float, default=0.0, help="a step edge of this height [m] ahead of the head")
    ap.add_argument("--push", action="append", default=[], metavar="TIME:SIDE",
                    help="the thesis's 520 g bottle hits the torso at TIME s from the front or the back")
    ap.add_argument("--json", default=None, metavar="FILE")
    ap.add_argument("--effort-fraction", default=None, metavar="CLASS=F[,CLASS=F]",
                    help="identification scans only: another fraction of the derived stall torque for a joint "
                         "class (head, arm, leg, HipYawPitch) than the calibrated one (docs/calibration.md)")
    _solver_arg(ap)


def _solver_arg(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--solver", default=None, metavar="ITERATIONS[,INNER]",
                    help="override Bullet's solver iterations (and fix the non-contact inner iterations; "
                         "without INNER they adapt to the HipYawPitch gear residual, as by default), "
                         "to check that an outcome does not depend on the solver's convergence")
    ap.add_argument("--physics-step", type=float, default=None, metavar="SECONDS",
                    help="override the physics step (0.001, 0.002, 0.0025, 0.005 or 0.01), "
                         "to check that an outcome does not depend on it")


PHYSICS_STEPS = (0.001, 0.00125, 0.002, 0.0025, 0.005, 0.01)


def _rt_priority_arg(p: argparse.ArgumentParser, scope: str = "") -> None:
    p.add_argument("--rt-priority", type=int, default=DEFAULT_RT_PRIORITY, metavar="N",
                   help=f"{scope}the real-time loop's processes under SCHED_FIFO: simulators at N, controllers and router "
                        f"at N+1 (default {DEFAULT_RT_PRIORITY}; 1..96; 0: normal scheduling; needs root, "
                        "CAP_SYS_NICE or RLIMIT_RTPRIO, else normal, and the services' logs say so)")


def _physics_step(value: float | None) -> float | None:
    if value is None:
        return None
    if not any(abs(value - s) < 1e-12 for s in PHYSICS_STEPS):
        raise UsageError(f"--physics-step {value}: choose one of {', '.join(str(s) for s in PHYSICS_STEPS)} "
                         "(it must divide the 10 ms frame)")
    return value


def _solver(text: str | None) -> tuple[int, int | None] | None:
    from services.sim.factory import check_solver

    if text is None:
        return None
    parts = str(text).split(",")
    try:
        if len(parts) > 2:
            raise ValueError
        it, inner = int(parts[0]), int(parts[1]) if len(parts) > 1 else None
    except ValueError:
        raise UsageError(f"--solver {text!r}: expected ITERATIONS or ITERATIONS,INNER (integers)") from None
    try:
        check_solver(it, inner)
    except ValueError as e:
        raise UsageError(f"--solver {text!r}: {e}") from None
    return it, inner


def _pushes(items) -> tuple:
    out = []
    for it in items:
        t, _, side = str(it).partition(":")
        try:
            out.append((float(t), side))
        except ValueError:
            raise UsageError(f"--push {it!r}: expected TIME:front or TIME:back") from None
    return tuple(out)


def _effort_fraction(text: str | None) -> tuple:
    if not text:
        return ()
    out = []
    for part in text.split(","):
        cls, eq, val = part.partition("=")
        try:
            out.append((cls.strip(), float(val)))
        except ValueError:
            raise UsageError(f"--effort-fraction {part!r}: expected CLASS=FRACTION, e.g. arm=0.66") from None
        if not eq:
            raise UsageError(f"--effort-fraction {part!r}: expected CLASS=FRACTION, e.g. arm=0.66")
    return tuple(out)


def _spec(args):
    from services.sim.factory import TrialSpec

    spec = TrialSpec(scenario=args.scenario, seed=args.seed, profile=args.randomize, slope_deg=args.slope_deg,
                     slope_dir=args.slope_dir, friction=args.friction, step_height=args.step_height,
                     pushes=_pushes(args.push), solver=_solver(args.solver),
                     physics_step=_physics_step(args.physics_step),
                     effort_fraction=_effort_fraction(getattr(args, "effort_fraction", None)))
    try:
        spec.validate()
    except ValueError as e:
        raise UsageError(str(e)) from None
    if args.step_height < 0 or args.step_height > 0.05:
        raise UsageError(f"--step-height {args.step_height}: must be within 0..0.05 m")
    return spec


def _write_json(path: str | None, data: dict, indent: int | None = 2) -> None:
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(json.dumps(data, indent=indent) + "\n", encoding="utf-8")


# ---------------------------------------------------------------------------------- commands
def cmd_scenarios(args) -> int:
    from services.sim.scenarios import SCENARIOS

    for s in SCENARIOS.values():
        print(f"{s.name:20s} {s.description}")
    return 0


def cmd_sim(args) -> int:
    """Hold the scenario's pose for --seconds and report the ground truth at the end."""
    from getup_core.messages import JointRequest
    from services.sim import scenarios as S
    from services.sim.factory import build
    from services.sim.render import SNAPSHOT_EVERY_FRAMES, contact_sheet, sheet_path, snapshot

    if not (args.seconds > 0 and math.isfinite(args.seconds)):
        raise UsageError(f"--seconds {args.seconds}: must be a positive number")
    spec = _spec(args)
    sim, start, cond = build(spec)
    try:
        sc = S.get(spec.scenario)
        req = JointRequest(start.pose, sc.hold)
        frames = int(round(args.seconds / 0.01))
        shots: list[Path] = []

        def shoot(k: int) -> None:
            shots.append(snapshot(sim, Path(args.snapshots) / f"{spec.scenario}_{k:05d}.png",
                                  label=f"{spec.scenario} t={sim.time:.2f}s"))

        wall0 = time.perf_counter()
        for k in range(frames):
            if args.snapshots and k % SNAPSHOT_EVERY_FRAMES == 0:
                shoot(k)
            sim.step(req)
        wall = time.perf_counter() - wall0
        if args.snapshots:
            shoot(frames)
            contact_sheet(shots, sheet_path(args.snapshots, spec.scenario))
        gt = sim.ground_truth()
        out = {
            "scenario": spec.scenario, "seed": spec.seed, "randomize": spec.profile, "seconds": args.seconds,
            "total_mass_kg": round(sim.total_mass, 5),
            "torso_pitch_deg": round(math.degrees(gt.torso_pitch), 2),
            "torso_roll_deg": round(math.degrees(gt.torso_roll), 2),
            "torso_height_m": round(float(gt.torso_position[2]), 4),
            "contact_links": list(gt.contact_links),
            "real_time_factor": round(frames * 0.01 / max(sim.physics_seconds, 1e-9), 2),
            "wall_seconds": round(wall, 3),
            "settle_seconds": start.settle_s,
            "condition": cond.summary(),
        }
    finally:
        sim.close()
    print(json.dumps(out, indent=2))
    _write_json(args.json, out)
    return 0


def _ablate(args) -> tuple[str, ...]:
    """--ablate's names (repeated or comma-separated), in order; EngineOptions checks them."""
    return tuple(dict.fromkeys(a.strip() for arg in (args.ablate or []) for a in arg.split(",") if a.strip()))


def _options(args):
    """The engine options of a command line (services.engine_setup.EngineOptions), checked."""
    from services.engine_setup import EngineOptions

    kw = dict(ablate=_ablate(args), motions_dir=getattr(args, "motions", None),
              first_motion=getattr(args, "first_motion", None),
              com_reference=getattr(args, "com_reference", None) or EngineOptions.com_reference)
    try:
        return EngineOptions(**kw)
    except ValueError as e:
        raise UsageError(str(e)) from None


def _motions_ok(directory: str | None = None, first_motion: str | None = None) -> None:
    """The motion set loads, and --first-motion (if given) is one of its motions."""
    from getup_core.keyframes import MotionError
    from services import motion_loader

    try:
        motions = motion_loader.load_dir(directory or motion_loader.MOTIONS_DIR)
    except MotionError as e:
        raise UsageError(f"motion set: {e}") from None
    if first_motion is not None and first_motion not in motions:
        raise UsageError(f"--first-motion {first_motion!r}: no such motion (choose from {', '.join(sorted(motions))})")


def cmd_run(args) -> int:
    """One trial, simulator and controller in lockstep in this process."""
    from services.plot import plot_traces
    from services.runner import ABLATIONS, Trace, run_trial

    spec = _spec(args)
    options = _options(args)
    if args.no_aborts:  # a failing attempt goes on until the robot has fallen (docs/calibration.md, "Figure 6.1")
        options = replace(options, aborts=False)
    ablate = options.ablate
    _motions_ok(options.motions_dir, options.first_motion)
    trace = Trace() if args.plot else None
    result = run_trial(spec, options, trace=trace, snapshots=args.snapshots)
    if args.plot:
        def label(abl, r):
            first = r["attempt_outcomes"][0]["outcome"] if r["attempt_outcomes"] else "-"
            return ((f"ablated: {', '.join(abl)}" if abl else "with the methods") + (", aborts off" if not options.aborts else "")
                    + f" (first attempt: {first})")
        columns = [(trace, label(ablate, result))]
        if set(ablate) != set(ABLATIONS):  # side by side: the same robot without the methods
            off = Trace()
            r_off = run_trial(spec, replace(options, ablate=ABLATIONS), trace=off)
            columns.append((off, label(ABLATIONS, r_off)))
        plot_traces(columns, args.plot, title=f"{spec.scenario} seed {spec.seed} ({spec.profile})")
    print(json.dumps(result, indent=2))
    _write_json(args.json, result)
    return 0


def _campaign(args):
    """(spec, engine options) of a many-trial command, with its --trials and --workers checked."""
    spec = _spec(args)
    options = _options(args)
    _motions_ok(options.motions_dir, options.first_motion)
    if args.trials < 1:
        raise UsageError(f"--trials {args.trials}: must be at least 1")
    if args.workers < 1:
        raise UsageError(f"--workers {args.workers}: must be at least 1")
    return spec, options


def cmd_evaluate(args) -> int:
    from services.evaluate import evaluate

    spec, options = _campaign(args)
    out = evaluate(spec, args.trials, workers=args.workers, options=options)
    summary = {k: v for k, v in out.items() if k != "results"}
    print(json.dumps(summary, indent=2))
    _write_json(args.json, out)
    return 0


def cmd_setpoints(args) -> int:
    """The balancer's setpoints from good runs (services/setpoints.py)."""
    from getup_core.keyframes import MotionError
    from services import motion_loader
    from services import setpoints as SP

    spec, options = _campaign(args)
    ablate = options.ablate or ("balancer",)
    options = replace(options, ablate=ablate)
    motions = motion_loader.load_dir()
    names = args.motion.split(",")
    for n in names:
        if n not in motions:
            raise UsageError(f"--motion {n!r}: no such motion (choose from {', '.join(sorted(motions))})")
    ends, good = SP.collect(spec, args.trials, args.workers, options)
    out = {"scenario": spec.scenario, "randomize": spec.profile, "seed": spec.seed, "trials": args.trials,
           "first_attempts_stood": good, "ablate": list(ablate), "shift_mm": args.shift_mm, "motions": {}}
    for n in names:
        rows = SP.setpoints(ends, n, args.shift_mm)
        out["motions"][n] = rows
        print(f"{n}: setpoints from {good} first attempts that stood")
        for r in rows:
            print(f"  {r['keyframe']:32s} n={r['n']:3d}  mean {r['mean']}  setpoint {r['setpoint']}")
        if args.write and rows:
            try:
                print(f"  wrote {SP.write(n, rows).name}")
            except MotionError as e:  # the good file stays as it was
                raise UsageError(f"--write {n}: {e}") from None
    _write_json(args.json, out)
    return 0


def cmd_bounds(args) -> int:
    """How the abort bounds separate attempts that stood from those that failed (services/abort_bounds.py)."""
    from services import abort_bounds as AB

    spec, options = _campaign(args)
    out = AB.study(spec, args.trials, args.workers, options)
    print(AB.format_table(out), end="")
    _write_json(args.json, out)
    return 0


def _check_set(files: list[str]) -> dict:
    """The motions of the files given, checked together with the other motion files of their folders.

    `next` and `include` name other motions of the set, so a correct file checked alone would fail
    on a reference its folder resolves; the set is what a controller would load.
    """
    import yaml

    from services import motion_loader

    given = [Path(f) for f in files]
    seen = {p.resolve() for p in given}
    siblings = []
    for folder in dict.fromkeys(p.parent for p in given):
        for path in sorted(folder.glob("*.yaml")):
            if path.resolve() not in seen:
                seen.add(path.resolve())
                siblings.append(path)
    motions = motion_loader.load_files(given + siblings)
    names = {yaml.safe_load(p.read_text(encoding="utf-8"))["name"] for p in given}  # valid: loaded above
    return {name: m for name, m in motions.items() if name in names}


def cmd_motions(args) -> int:
    from getup_core.keyframes import MotionError
    from services import motion_loader

    if args.action == "schema":
        text = json.dumps(motion_loader.schema(), indent=2) + "\n"
        if args.out:
            Path(args.out).write_text(text, encoding="utf-8")
        else:
            sys.stdout.write(text)
        return 0
    try:
        motions = _check_set(args.files) if args.files else motion_loader.load_dir()
    except MotionError as e:
        print(f"nao-getup motions check: error: {e}", file=sys.stderr)
        return 2
    for name, m in sorted(motions.items()):
        kfs = m.keyframes()
        print(f"ok {name:14s} {len(kfs):2d} keyframes, {sum(k.duration for k in kfs):.2f} s in all branches"
              + (f", next {m.next}" if m.next else ""))
    return 0


def cmd_table(args) -> int:
    from services.report import PRESETS, SCENARIOS, preset_table, table
    from services.sim.profiles import PROFILES

    if args.preset is not None:
        if args.preset not in PRESETS:
            raise UsageError(f"--preset {args.preset!r}: choose from {', '.join(PRESETS)}")
        if args.trials is not None and args.trials < 1:
            raise UsageError(f"--trials {args.trials}: must be at least 1")
        if args.render:
            from services.report import render_preset
            try:
                print(render_preset(args.preset, args.out), end="")
            except FileNotFoundError as e:
                raise UsageError(str(e)) from None
            return 0
        _motions_ok()
        print(preset_table(args.preset, args.trials, args.seed, args.workers, args.out, _options(args), args.fresh), end="")
        return 0
    if args.trials is None:
        args.trials = 50
    if args.seed is None:
        args.seed = 1000

    if args.randomize not in PROFILES:
        raise UsageError(f"unknown randomization profile {args.randomize!r} (choose from {', '.join(PROFILES)})")
    scen = tuple(args.scenarios.split(",")) if args.scenarios else SCENARIOS
    from services.sim.scenarios import SCENARIOS as ALL
    for s in scen:
        if s not in ALL:
            raise UsageError(f"unknown scenario {s!r}")
    _motions_ok()
    print(table(args.trials, args.seed, args.randomize, args.workers, args.out, scen, _options(args),
                _solver(args.solver), _physics_step(args.physics_step)), end="")
    return 0


def cmd_bench(args) -> int:
    from services import bench

    if args.what == "sim":
        if not (args.seconds > 0 and args.seconds <= 600):
            raise UsageError(f"--seconds {args.seconds:g}: simulated seconds per run must be in (0, 600]")
        if args.repeats < 1:
            raise UsageError(f"--repeats {args.repeats}: at least one run per workload")
        out = bench.bench_sim(seconds=args.seconds, repeats=args.repeats, solver=_solver(args.solver))
    elif args.what == "physics":
        out = bench.bench_physics()
    elif args.what == "controller":
        out = bench.bench_controller()
    elif args.what == "servo":
        from services import bench_robot
        out = bench_robot.bench_servo()
    elif args.what == "thermal":
        from services import bench_robot
        out = bench_robot.bench_thermal()
    elif args.what == "kinematics":
        from services import bench_kinematics
        out = bench_kinematics.run()
    elif args.what == "loop":
        from services import bench_loop, up
        if not 1 <= args.robots <= 64:
            raise UsageError(f"--robots {args.robots}: choose 1..64")
        if not 1 <= args.seconds <= 3600:
            raise UsageError(f"--seconds {args.seconds:g}: real-time seconds must be in [1, 3600]")
        _loop_args_ok(args)
        if args.capacity:
            out = bench_loop.capacity(args.robots, args.seconds, args.sim_processes,
                                      progress=lambda line: print(line, flush=True), pipeline=not args.no_pipeline,
                                      rt_priority=up.rt_from_cli(args.rt_priority))
            print(json.dumps(out, indent=2))
            print(f"bench loop --capacity: {out['robots_in_real_time']} robot(s) within "
                  f"{bench_loop.TARGET_LATE_SHARE:.1%} late frames")
            _write_json(args.json, out)
            return 0
        out = bench_loop.run(args.robots, args.seconds, sim_processes=args.sim_processes, pipeline=not args.no_pipeline,
                             rt_priority=up.rt_from_cli(args.rt_priority))
    else:  # pragma: no cover - argparse restricts choices
        raise UsageError(f"unknown benchmark {args.what!r}")
    print(json.dumps(out, indent=2))
    if args.what == "loop":
        from services import bench_loop
        print(bench_loop.headline(out))
    _write_json(args.json, out)
    return 0


def cmd_play(args) -> int:
    """Back-to-back get-ups on one robot; the leg joints' temperatures after each."""
    from services import play as P
    from services.sim.profiles import PROFILES
    from services.sim.scenarios import SCENARIOS

    if args.getups < 1 or args.getups > 1000:
        raise UsageError(f"--getups {args.getups}: must be 1..1000")
    if args.randomize not in PROFILES:
        raise UsageError(f"unknown randomization profile {args.randomize!r} (choose from {', '.join(PROFILES)})")
    if args.scenario not in SCENARIOS or args.scenario in ("standing",):
        raise UsageError(f"--scenario {args.scenario!r}: choose a lying or falling scenario")
    if not (0.0 <= args.stand_seconds <= 600.0):
        raise UsageError(f"--stand-seconds {args.stand_seconds:g}: must be within 0..600")
    if not (1 <= args.robots <= 1000):
        raise UsageError(f"--robots {args.robots}: must be 1..1000")
    if args.workers < 1:
        raise UsageError(f"--workers {args.workers}: must be at least 1")
    if not (0.0 <= args.walk_seconds <= 3600.0):
        raise UsageError(f"--walk-seconds {args.walk_seconds:g}: must be within 0..3600")
    _motions_ok()
    if args.robots > 1:
        return _play_campaign(args, P)
    names = P.LEG_JOINTS
    print("get-up  stood  attempts  " + "  ".join(f"{n[:1]}{n[1:].replace('HipYawPitch', 'HYP').replace('Pitch', 'P').replace('Roll', 'R'):>7s}" for n in names))

    def show(r):
        outs = ",".join(a["outcome"][:5] for a in r.attempts) or "-"
        print(f"{r.index:6d}  {'yes' if r.stood else 'NO':5s}  {outs:8s}  " + "  ".join(f"{r.temperatures[n]:8d}" for n in names),
              flush=True)

    recs = P.play(args.getups, seed=args.seed, profile=args.randomize, scenario=args.scenario,
                  stand_s=args.stand_seconds, walk_s=args.walk_seconds, progress=show)
    summ = P.summary(recs)
    print(json.dumps(summ, indent=2))
    _write_json(args.json, {"summary": summ, "getups": [r.to_dict() for r in recs]})
    return 0


def _play_campaign(args, P) -> int:
    """`play --robots N`: one line per robot as it finishes, then the pooled per-attempt figures."""
    def show(seed, recs):
        summ = P.summary(recs)
        print(f"robot {seed}: stood {summ['stood']}/{summ['getups']} get-ups, attempts {summ['attempts_stood']}/"
              f"{summ['attempts']}, knees {summ['knee_C']['first']:.0f} -> {summ['knee_C']['last']:.0f} C", flush=True)

    out = P.campaign(args.robots, args.getups, seed=args.seed, workers=args.workers, progress=show,
                     profile=args.randomize, scenario=args.scenario, stand_s=args.stand_seconds, walk_s=args.walk_seconds)
    print(P.format_campaign(out), end="")
    _write_json(args.json, out, indent=None)  # every get-up of every robot: compact
    return 0


def cmd_demo(args) -> int:
    from services import demo

    return demo.main(args)


def _loop_args_ok(args) -> None:
    from services.up import check_rt_priority, check_sim_processes

    try:
        check_sim_processes(args.sim_processes, args.robots)
        if args.rt_priority != 0:
            check_rt_priority(args.rt_priority)
    except ValueError as e:
        raise UsageError(str(e)) from None


def _system_args(args):
    from getup_core import rules as R
    from services.sim.scenarios import SCENARIOS

    if not 1 <= args.robots <= 64:
        raise UsageError(f"--robots {args.robots}: choose 1..64")
    if args.scenario is not None and args.scenario not in SCENARIOS:
        raise UsageError(f"--scenario {args.scenario!r}: choose from {', '.join(SCENARIOS)}")
    if args.falls not in ("none", "random"):
        raise UsageError(f"--falls {args.falls!r}: choose none or random")
    _loop_args_ok(args)
    if args.duration is not None and not 1 <= args.duration <= 24 * 3600:
        raise UsageError(f"--duration {args.duration:g}: seconds in [1, 86400]")
    try:
        R.get(args.rules)
    except ValueError as e:
        raise UsageError(str(e)) from None


def cmd_up(args) -> int:
    from pathlib import Path

    from services import up

    _system_args(args)
    _motions_ok()
    system = up.build(args.robots, Path(args.out), port=args.port, scenario=args.scenario, falls=args.falls,
                      rules=args.rules, mode=args.mode, seed=args.seed, profile=args.randomize,
                      monitor=not args.no_monitor, record=not args.no_record, foxglove_port=args.foxglove_port,
                      prefix=args.prefix, sim_processes=args.sim_processes, pipeline=not args.no_pipeline,
                      ablate=_options(args).ablate, rt_priority=up.rt_from_cli(args.rt_priority, args.mode))
    print(f"up: router on {system.endpoint} (watch from another terminal: nao-getup monitor --connect {system.endpoint}); "
          f"{args.robots} robot(s); rules {args.rules}; logs in {args.out}/", flush=True)
    summary = up.run(system, args.duration)
    for line in up.report(summary):
        print(f"up: {line}")
    path = args.json or str(Path(args.out) / "summary.json")
    _write_json(path, summary)
    print(f"up: summary {path}" + (f", recording {summary['recording']} ({up.RECORDING_HINT})" if summary.get("recording") else ""))
    return 0


def cmd_plot(args) -> int:
    from services import recording

    try:
        png, robot, ep = recording.plot(args.recording, args.out, args.robot, args.episode)
    except ValueError as e:
        raise UsageError(str(e)) from None
    print(f"plot: figure 6.1 of {robot}, episode {ep}: {png}")
    return 0


SERVICES = {"router": "services.bus.router", "sim-service": "services.simulator_service",
            "controller": "services.controller_service", "supervisor": "services.supervisor_service",
            "monitor": "services.monitor_service"}


def run_service(name: str, argv: list[str]) -> int:
    """Run one service in this process (what `up` starts as separate processes); it parses its own options."""
    import importlib

    return int(importlib.import_module(SERVICES[name]).main(argv) or 0)


def _variant_args(p: argparse.ArgumentParser) -> None:
    """The options that study a motion: another motion set, or one motion forced first."""
    p.add_argument("--motions", default=None, metavar="DIR",
                   help="a variant motion set (a copy of motions/ with a change under study) instead of motions/")
    p.add_argument("--first-motion", default=None, metavar="NAME",
                   help="play this motion at the first decision instead of the one the engine chooses "
                        "(e.g. front, which otherwise runs only after a failed front_fast); later attempts choose as usual")


def build_parser() -> argparse.ArgumentParser:
    from getup_core.engine import COM_REFERENCES, DEFAULT_COM_REFERENCE

    ap = argparse.ArgumentParser(prog="nao-getup", description="NAO V5 get-up: simulator, controller, evaluation")
    sub = ap.add_subparsers(dest="cmd", required=True)

    sub.add_parser("scenarios", help="list the named start scenarios").set_defaults(fn=cmd_scenarios)

    p = sub.add_parser("sim", help="hold a scenario's pose in the simulator and report ground truth")
    _common_world(p)
    p.add_argument("--seconds", type=float, default=2.0)
    p.add_argument("--snapshots", default=None, metavar="DIR",
                   help="write a PNG every 0.25 s and all of them in DIR/<scenario>_sheet.png")
    p.set_defaults(fn=cmd_sim)

    p = sub.add_parser("run", help="one get-up trial: simulator and controller in lockstep, in one process")
    _common_world(p)
    p.add_argument("--ablate", action="append", default=[], help="switch methods off: balancer,compensation,conditions (any subset)")
    p.add_argument("--plot", default=None, metavar="FILE.png",
                   help="the thesis's figure 6.1 panels, beside the same trial without the methods")
    p.add_argument("--no-aborts", action="store_true",
                   help="the engine never aborts: a failing attempt goes on until the robot has fallen")
    p.add_argument("--snapshots", default=None, metavar="DIR",
                   help="write PNG images every 0.25 s, and all of them in one image, DIR/<scenario>_sheet.png")
    _variant_args(p)
    p.set_defaults(fn=cmd_run)

    p = sub.add_parser("evaluate", help="many seeded trials in parallel, with a summary")
    _common_world(p)
    p.add_argument("--trials", type=int, default=50)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--ablate", action="append", default=[], help="switch methods off: balancer,compensation,conditions (any subset)")
    _variant_args(p)
    p.add_argument("--com-reference", default=DEFAULT_COM_REFERENCE, choices=COM_REFERENCES,
                   help="the balancer's CoM_foot: the soles as the reference of up where both lie flat in one plane, else the fused IMU angles (feet, the default), or the fused angles always (fused); docs/methods.md")
    p.set_defaults(fn=cmd_evaluate)

    p = sub.add_parser("table", help="campaigns as a table: all get-up scenarios on one profile, or a preset")
    p.add_argument("--preset", default=None, help="calibration (the thesis's figures), methods or numerics")
    p.add_argument("--render", action="store_true", help="(preset) the table again from the campaigns in --out, rerunning nothing")
    p.add_argument("--fresh", action="store_true",
                   help="(preset) run every row, even one whose campaign (same code, data, spec, options, trials) is already under --out")
    p.add_argument("--trials", type=int, default=None, help="seeds per row (default 50; a preset has its own)")
    p.add_argument("--seed", type=int, default=None, help="first seed (default 1000; a preset has its own)")
    p.add_argument("--randomize", default="none")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--scenarios", default=None, help="comma-separated subset")
    p.add_argument("--ablate", action="append", default=[], help="balancer,compensation,conditions (any subset)")
    p.add_argument("--out", default="results",
                   help="where the campaigns go (a preset's into OUT/<preset>/, or OUT itself if it is named after the preset)")
    p.add_argument("--com-reference", default=DEFAULT_COM_REFERENCE, choices=COM_REFERENCES,
                   help="(preset) the balancer's CoM_foot estimate for every row (see evaluate)")
    _solver_arg(p)
    p.set_defaults(fn=cmd_table)

    p = sub.add_parser("setpoints", help="the balancer's CoM_foot setpoints from the first attempts that stood")
    _common_world(p)
    p.add_argument("--motion", required=True, help="motion(s) to set, comma-separated (e.g. front_fast)")
    p.add_argument("--trials", type=int, default=40)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--shift-mm", type=float, default=5.0, help="shift in the direction the CoM moves")
    p.add_argument("--ablate", action="append", default=[], help="engine for the runs (default: balancer)")
    p.add_argument("--write", action="store_true", help="write the setpoints into the motion files")
    p.set_defaults(fn=cmd_setpoints)

    p = sub.add_parser("bounds", help="the abort bounds against data: false aborts and missed falls (aborts off)")
    _common_world(p)
    p.add_argument("--trials", type=int, default=100)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--ablate", action="append", default=[], help="balancer,compensation,conditions (any subset)")
    p.set_defaults(fn=cmd_bounds)

    p = sub.add_parser("motions", help="check motion files, or print their JSON Schema")
    p.add_argument("action", choices=["check", "schema"])
    p.add_argument("files", nargs="*", help="motion files (default: motions/*.yaml)")
    p.add_argument("--out", default=None, help="schema: write to this file")
    p.set_defaults(fn=cmd_motions)

    p = sub.add_parser("bench", help="benchmarks (not tests): sim real-time factor, controller step time")
    p.add_argument("what", choices=["sim", "physics", "controller", "servo", "thermal", "kinematics", "loop"])
    p.add_argument("--seconds", type=float, default=6.0, help="simulated seconds per run (sim); wall seconds (loop)")
    p.add_argument("--robots", type=int, default=1, help="(loop) robots in the simulator service")
    p.add_argument("--sim-processes", type=int, default=1, metavar="K",
                   help="(loop) split the robots over K simulator processes (default 1: one process for all)")
    p.add_argument("--repeats", type=int, default=5, help="(sim) runs per workload and scenario; more runs steady the median")
    p.add_argument("--no-pipeline", action="store_true",
                   help="(loop) the simulator steps each frame at its tick and sends it after, as before (for comparison)")
    _rt_priority_arg(p, "(loop) ")
    p.add_argument("--capacity", action="store_true",
                   help="(loop) run 1, 2, ... --robots robots until a run has 0.1 %% late frames or more: how many fit")
    p.add_argument("--json", default=None, metavar="FILE")
    p.add_argument("--solver", default=None, metavar="ITERATIONS[,INNER]", help="(sim) other solver settings")
    p.set_defaults(fn=cmd_bench)

    p = sub.add_parser("play", help="back-to-back get-ups on one robot (fall, get up, fall again): heat from use")
    p.add_argument("--getups", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--randomize", default="none", metavar="PROFILE")
    p.add_argument("--scenario", default="back", help="how the robot lies before the first get-up")
    p.add_argument("--stand-seconds", type=float, default=2.0, help="standing between a get-up and the next fall")
    p.add_argument("--walk-seconds", type=float, default=0.0,
                   help="walking-like load on the leg motors' heat between a get-up and the next fall (thermal model only)")
    p.add_argument("--robots", type=int, default=1,
                   help="play this many robots (seeds SEED, SEED+1, ...) and pool their attempts by the legs' heat")
    p.add_argument("--workers", type=int, default=1, help="(with --robots) processes")
    p.add_argument("--json", default=None, metavar="FILE")
    p.set_defaults(fn=cmd_play)

    p = sub.add_parser("demo", help="the main job on an embedded default (what `make demo` runs)")
    p.add_argument("--seconds", type=float, default=60.0, help="how long the system runs")
    p.add_argument("--in-process", action="store_true", help="one get-up in one process instead (no bus)")
    p.set_defaults(fn=cmd_demo)

    p = sub.add_parser("up", help="the whole system as separate processes: router, simulator, controllers, supervisor, monitor")
    p.add_argument("--robots", type=int, default=2)
    p.add_argument("--scenario", default=None, help="start scenario of every robot (default: front and back in turn)")
    p.add_argument("--falls", default="random", help="random: robots that stood are pushed over again; none")
    p.add_argument("--duration", type=float, default=None, help="seconds (default: until Ctrl-C)")
    p.add_argument("--rules", default="spl2024", help="spl2024 | spl2018 | spl2017")
    p.add_argument("--json", default=None, metavar="FILE", help="write the summary here")
    p.add_argument("--mode", default="realtime", choices=("realtime", "lockstep"))
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--randomize", default="none", metavar="PROFILE")
    p.add_argument("--port", type=int, default=None, help="router port on 127.0.0.1 (default 7447 if free, else any free one)")
    p.add_argument("--prefix", default="", help="key prefix")
    p.add_argument("--out", default="out/up", help="logs, counters and the recording go here")
    p.add_argument("--no-monitor", action="store_true",
                   help="no terminal table (the monitor still records and serves Foxglove unless --no-record and no --foxglove-port)")
    p.add_argument("--no-record", action="store_true", help="no MCAP recording")
    p.add_argument("--ablate", action="append", default=[],
                   help="the controllers without these methods: balancer,compensation,conditions (any subset)")
    p.add_argument("--foxglove-port", type=int, default=None, help="serve the live topics to Foxglove on this port")
    p.add_argument("--sim-processes", type=int, default=1, metavar="K",
                   help="split the robots over K simulator processes (default 1: one process for all)")
    p.add_argument("--no-pipeline", action="store_true",
                   help="the simulator steps each frame at its tick and sends it after, as before (for comparison)")
    _rt_priority_arg(p)
    p.set_defaults(fn=cmd_up)

    p = sub.add_parser("plot", help="figure 6.1 of one get-up from an MCAP recording")
    p.add_argument("recording")
    p.add_argument("--robot", default=None)
    p.add_argument("--episode", type=int, default=None, help="which get-up (0, 1, ...; default: the first)")
    p.add_argument("--out", default="fig61_recording.png", metavar="FILE.png")
    p.set_defaults(fn=cmd_plot)

    for name, desc in (("router", "the Zenoh router (a Python session in router mode)"),
                       ("sim-service", "the simulator service for N robots"),
                       ("controller", "the controller service for one robot"),
                       ("supervisor", "fall detection and the league's rules"),
                       ("monitor", "live table, Foxglove WebSocket, MCAP recording")):
        sub.add_parser(name, help=desc + f" (nao-getup {name} -h for its options)", add_help=False)
    return ap


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in SERVICES:
        return run_service(argv[0], argv[1:])
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        if getattr(args, "seed", None) is not None and args.seed < 0:
            raise UsageError(f"--seed {args.seed}: a seed is a non-negative integer")
        return int(args.fn(args) or 0)
    except UsageError as e:
        print(f"nao-getup {args.cmd}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
