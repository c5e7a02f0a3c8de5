"""Benchmarks (not tests): the simulator's real-time factor and the controller's step time.

Figures are percentiles over many frames; run them on a quiet machine and repeat, they are
not assertions.
"""
from __future__ import annotations

import platform
import time
from dataclasses import dataclass, field

import numpy as np


def _pct(xs, ps=(50, 99)) -> dict:
    a = np.asarray(xs, float)
    out = {f"p{p}": round(float(np.percentile(a, p)), 4) for p in ps}
    out["max"] = round(float(a.max()), 4)
    return out


def _pin_one_core() -> int | None:
    """Run on one core (the target is 'one robot on one core'); returns the core or None."""
    import os

    try:
        core = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {core})
        return core
    except (AttributeError, OSError):
        return None


def host() -> dict:
    """Which machine a figure comes from: the CPU's model and count. This VM's speed changes
    from hour to hour and its host may change between sessions, so a benchmark file names its CPU."""
    import os

    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            model = next((ln.split(":", 1)[1].strip() for ln in f if ln.startswith("model name")), model)
    except OSError:
        pass
    return {"cpu": model, "cpus": os.cpu_count(), "machine": platform.machine(), "python": platform.python_version()}


def reference_loop_ms() -> float:
    """Wall time of a fixed pure-Python loop (3 million additions) [ms]: how fast this machine is
    right now. On a shared VM it tells a slow machine from a slow simulator; it is reported, never
    used to correct a figure."""
    times = []
    for _ in range(3):  # the median of three
        t = time.perf_counter()
        s = 0
        for i in range(3_000_000):
            s += i
        times.append(time.perf_counter() - t)
    return round(sorted(times)[1] * 1e3, 1)


@dataclass
class _Probe:
    """What the untimed rerun of a get-up records: the gear residual per frame [deg], the
    seconds spent inside Bullet's stepSimulation, and the physics steps run (all, and those the
    adaptive solver boosted)."""

    gaps: list[float] = field(default_factory=list)
    physics_s: float = 0.0
    steps: int = 0
    boosted: int = 0


def _getup_lockstep(scenario: str, seed: int, seconds: float, probe: _Probe | None = None, solver=None
                    ) -> tuple[float, float, list[float]]:
    """Simulator and controller in lockstep for a get-up: (sim seconds of stepping, loop seconds, frame ms).
    With `probe` (the untimed rerun), also records the HipYawPitch gear residual and Bullet's share."""
    from services.engine_setup import load_engine
    from services.loop import trial_loop
    from services.sim.factory import TrialSpec

    engine = load_engine()
    robot = _TimedRobot(probe)
    try:
        t0 = time.perf_counter()
        trial_loop(robot, TrialSpec(scenario=scenario, seed=seed, solver=solver), engine.step, int(round(seconds / 0.01)))
        loop_s = time.perf_counter() - t0 - robot.reset_s
        if probe is not None:
            probe.steps += robot.sim.physics_steps
            probe.boosted += robot.sim.boosted_steps
        return sum(robot.ms) / 1e3, loop_s, robot.ms
    finally:
        robot.close()


class _TimedRobot:
    """The in-process simulator with every `step` timed (and, with a probe, Bullet's share and the
    HipYawPitch gear residual recorded); the set-up in `reset` is not part of the loop time."""

    def __init__(self, probe: _Probe | None) -> None:
        from services.robot import SimRobot

        self.inner = SimRobot()
        self.probe = probe
        self.ms: list[float] = []
        self.reset_s = 0.0

    @property
    def sim(self):
        return self.inner.sim

    def reset(self, spec):
        t = time.perf_counter()
        f = self.inner.reset(spec)
        probe = self.probe
        if probe is not None:
            bullet = self.sim._step_physics

            def timed_physics():
                a = time.perf_counter()
                bullet()
                probe.physics_s += time.perf_counter() - a
            self.sim._step_physics = timed_physics
        self.reset_s = time.perf_counter() - t
        return f

    def step(self, request):
        a = time.perf_counter()
        f = self.inner.step(request)
        self.ms.append((time.perf_counter() - a) * 1e3)
        if self.probe is not None:
            self.probe.gaps.append(float(np.degrees(self.sim.gear_residual())))
        return f

    def truth(self):
        return self.inner.truth()

    def close(self) -> None:
        self.inner.close()


def _lying_held(scenario: str, seed: int, seconds: float, solver=None) -> tuple[float, float, list[float]]:
    """A standing robot pushed over that keeps holding its stand pose while lying (worst case:
    every joint pressed against the floor, many contacts)."""
    from getup_core.messages import JointRequest
    from services.sim import scenarios as S
    from services.sim.factory import TrialSpec, build

    sim, start, _ = build(TrialSpec(scenario=scenario, seed=seed, solver=solver))
    try:
        req = JointRequest(start.pose, S.get(scenario).hold)
        ms = []
        t0 = time.perf_counter()
        for _ in range(int(round(seconds / 0.01))):
            a = time.perf_counter()
            sim.step(req)
            ms.append((time.perf_counter() - a) * 1e3)
        wall = time.perf_counter() - t0
        return wall, wall, ms
    finally:
        sim.close()


def bench_sim(seconds: float = 6.0, repeats: int = 5, solver: tuple[int, int] | None = None) -> dict:
    """One robot, in lockstep, on one core. Two workloads, each repeated (this VM's neighbours make
    single runs swing by +-30 %): get-ups (back and front, the controller in the loop; the figure
    is the simulator's own stepping, the loop figure adds the controller) and a fallen robot that
    holds its stand pose while lying (the worst case for contacts). The get-ups are then rerun untimed
    to measure the HipYawPitch gear residual and how often the adaptive solver boosted."""
    from services.sim import simulator as SIM

    if solver is None:
        iterations = SIM.SOLVER_ITERATIONS
        inner = (f"adaptive: {SIM.SOLVER_INNER_ITERATIONS}, {SIM.BOOST_INNER_ITERATIONS} for {SIM.BOOST_STEPS} steps "
                 f"after a gear residual over {SIM.GEAR_TOLERANCE_DEG} deg")
    else:
        iterations, inner = solver

    core = _pin_one_core()
    ref_before = reference_loop_ms()
    out = {"benchmark": "sim", "runs_per_workload": repeats, "simulated_seconds_per_run": seconds,
           "pinned_core": core, "physics_step_s": SIM.PHYSICS_STEP, "solver_iterations": iterations, "solver_inner_iterations": inner,
           "target_real_time_factor": 15.0, "host": host()}
    for name, fn, scenarios in (("getup", _getup_lockstep, ("back", "front")), ("lying_held", _lying_held, ("fall-front",))):
        sim_rtf, loop_rtf, ms = [], [], []
        for r in range(repeats):
            for sc in scenarios:
                step_s, loop_s, m = fn(sc, r, seconds, solver=solver)
                sim_rtf.append(seconds / step_s)
                loop_rtf.append(seconds / loop_s)
                ms += m
        out[name] = {"scenarios": list(scenarios),
                     "real_time_factor_median": round(float(np.median(sim_rtf)), 2),
                     "real_time_factor_runs": [round(x, 2) for x in sim_rtf],
                     "loop_real_time_factor_median": round(float(np.median(loop_rtf)), 2),
                     "frame_step_ms": _pct(ms)}
    probe = _Probe()
    step_total = 0.0
    for r in range(repeats):
        for sc in ("back", "front"):
            step_total += _getup_lockstep(sc, r, seconds, probe, solver=solver)[0]
    out["getup"]["hip_yaw_pitch_gap_deg"] = _pct(probe.gaps, (50, 95))
    out["getup"]["physics_share_of_step"] = round(probe.physics_s / step_total, 3)
    out["getup"]["boosted_share_of_physics_steps"] = round(probe.boosted / max(1, probe.steps), 3)
    out["reference_loop_ms"] = {"before": ref_before, "after": reference_loop_ms()}
    return out


def bench_physics(seconds: float = 4.0, seeds: tuple[int, ...] = (3, 4, 5)) -> dict:
    """The same lying and falling trials at 2, 5 and 10 ms: the contact chatter behind the choice of
    5 ms before issue 9 (the default is 2.5 ms since 2026-12-21, for the calibration's numerics;
    docs/physics.md, "Physics step").

    'chatter' is the largest per-joint RMS joint velocity [rad/s] over the last 3 s, while the
    robot lies (or has fallen) and holds its pose: an honest contact model keeps it near zero.
    It depends on how each seed's robot came to rest, so each row gives the median and the
    largest over the seeds; pitch and height are the median over the seeds.
    """
    from getup_core.messages import JointRequest
    from services.sim import scenarios as S
    from services.sim.factory import TrialSpec, build

    rows = []
    for dt in (0.002, 0.005, 0.01):
        for scenario in ("back", "front", "fall-front"):
            chatter, pitch, height, sim_s, wall_s = [], [], [], 0.0, 0.0
            for seed in seeds:
                sim, start, _ = build(TrialSpec(scenario=scenario, seed=seed, physics_step=dt))
                try:
                    req = JointRequest(start.pose, S.get(scenario).hold)
                    frames = int(round(seconds / 0.01))
                    qd = []
                    t0 = time.perf_counter()
                    for k in range(frames):
                        sim.step(req)
                        if k >= frames - 300:
                            qd.append(sim.joint_states()[1])
                    wall_s += time.perf_counter() - t0
                    sim_s += seconds
                    gt = sim.ground_truth()
                    chatter.append(float(np.sqrt((np.asarray(qd) ** 2).mean(0)).max()))
                    pitch.append(float(np.degrees(gt.torso_pitch)))
                    height.append(float(gt.torso_position[2]))
                finally:
                    sim.close()
            rows.append({"physics_step_s": dt, "scenario": scenario, "seeds": list(seeds),
                         "real_time_factor": round(sim_s / wall_s, 2),
                         "chatter_rad_s_median": round(float(np.median(chatter)), 3),
                         "chatter_rad_s_max": round(max(chatter), 3),
                         "final_pitch_deg": round(float(np.median(pitch)), 1),
                         "final_height_m": round(float(np.median(height)), 3)})
    return {"benchmark": "physics", "rows": rows}


def bench_controller() -> dict:
    from services import bench_controller as bc

    return bc.run()
