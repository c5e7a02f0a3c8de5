"""`nao-getup up`: the whole system as separate processes on one machine.

It starts, in this order: a router (a Python Zenoh session in router mode), the simulator
service for N robots, one controller per robot, the supervisor and (optionally) the monitor,
every service a peer on loopback that finds the others through the router. It restarts a service
that crashed (exit code not 0, at most `max_restarts` times each; not one that refused its
arguments with exit code 2, such as a monitor whose Foxglove port is taken), stops everything cleanly on
Ctrl-C or after `--duration`, and writes a summary JSON:

- per robot: falls, get-ups, successes, times to start and to stand, penalties (the supervisor);
- the loop latency p50/p99/max and late frames (the simulator), the controllers' counters, and
  which services were restarted and which refused their arguments;
- each service's share of a core (`cpu`, from /proc), counted from CPU_FROM_S after the start.

Each service's log goes to <out>/<service>.log; the monitor's table goes to the terminal.
"""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from .bus import session as zs

USAGE_EXIT = 2  # every service's exit code for input it refuses; restarting cannot help
# SCHED_FIFO priority of the real-time loop's simulators (controllers and router one above), the
# CLI's default for `up`, `demo` and `bench loop` (0 there: normal scheduling). 10 sits above every
# normal process and far below the kernel's own threads (watchdog 50, migration 99).
DEFAULT_RT_PRIORITY = 10


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def default_port(preferred: int = 7447) -> int:
    """The embedded default's router port if it is free (so `nao-getup monitor` in another terminal
    finds the system without options), else any free port."""
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", preferred))
            return preferred
        except OSError:
            pass
    return free_port()


@dataclass
class Service:
    name: str
    argv: list[str]
    log: Path | None
    proc: subprocess.Popen | None = None
    restarts: int = 0
    refused: bool = False
    _fh: object = None

    def start(self) -> None:
        out = None
        if self.log is not None:
            self._fh = open(self.log, "a")
            out = self._fh
        env = dict(os.environ, PYTHONUNBUFFERED="1", **{zs.PARENT_ENV: str(os.getpid())})
        self.proc = subprocess.Popen(self.argv, stdout=out, stderr=subprocess.STDOUT if out else None, env=env,
                                     start_new_session=True)

    def stop(self, timeout: float = 8.0) -> None:
        if self.proc is None or self.proc.poll() is not None:
            return
        self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(2.0)

    def close(self) -> None:
        if self._fh is not None:
            self._fh.close()


@dataclass
class System:
    """The processes of one deployment; `services` in start order."""

    port: int
    out: Path
    prefix: str = ""
    services: list[Service] = field(default_factory=list)
    max_restarts: int = 3
    stopping: bool = False
    rt_priority: int | None = None  # asked for (`build`); what each service got is in the CPU window

    @property
    def refused(self) -> list[str]:
        """The services that exited with USAGE_EXIT and were not restarted."""
        return [s.name for s in self.services if s.refused]

    @property
    def endpoint(self) -> str:
        return f"tcp/127.0.0.1:{self.port}"

    def bus_args(self) -> list[str]:
        a = ["--connect", self.endpoint]
        return a + (["--prefix", self.prefix] if self.prefix else [])

    def add(self, name: str, module: str, args: list[str], log: bool = True, bus: bool = True) -> Service:
        argv = [sys.executable, "-m", module] + (self.bus_args() if bus else []) + args
        s = Service(name, argv, self.out / f"{name}.log" if log else None)
        self.services.append(s)
        return s

    def get(self, name: str) -> Service:
        return next(s for s in self.services if s.name == name)

    def start(self) -> None:
        self.out.mkdir(parents=True, exist_ok=True)
        for s in self.services:
            s.start()
            if s.name == "router":
                time.sleep(0.3)

    def watch(self) -> list[str]:
        """Restart what crashed; returns the names restarted now."""
        restarted = []
        for s in self.services:
            rc = s.proc.poll() if s.proc is not None else None
            if rc is None or self.stopping:
                continue
            if rc == USAGE_EXIT:  # it refused its arguments (a port in use, a bad path): it would again
                s.refused = True
                continue
            if rc != 0 and s.restarts < self.max_restarts:
                s.restarts += 1
                s.start()
                restarted.append(s.name)
        return restarted

    def stop(self) -> None:
        """Stop the simulator first (no more frames), then the supervisor and the monitor (so that a
        controller's shutdown is not reported as a lost controller), the controllers, the router last."""
        self.stopping = True
        order = sorted(self.services, key=lambda s: 0 if is_sim(s.name)
                       else 9 if s.name == "router" else 2 if s.name.startswith("ctl") else 1)
        for s in order:
            s.stop()
            s.close()


def build(robots: int, out: Path, port: int | None = None, scenario: str | None = None, falls: str = "random",
          rules: str = "spl2024", mode: str = "realtime", seed: int = 0, profile: str = "none",
          monitor: bool = True, record: bool = True, foxglove_port: int | None = None, supervisor: bool = True,
          controllers: bool = True, prefix: str = "", truth_detail: bool = True, sim_processes: int = 1,
          pipeline: bool = True, ablate: tuple[str, ...] = (), rt_priority: int | None = None) -> System:
    """The services of `robots` robots. `sim_processes` > 1 splits the robots over that many
    simulator processes (robot i in process i mod K), each stepping its own robots' worlds: the
    physics of different processes then runs on different cores, which one process with the GIL
    cannot do. `rt_priority` N runs the loop's processes under SCHED_FIFO: the simulators at N, the
    controllers and the router at N + 1, so that answering a frame preempts stepping the next
    (a FIFO thread is not preempted at its own priority); the supervisor and the monitor, which
    only watch, stay at normal priority."""
    check_sim_processes(sim_processes, robots)
    check_rt_priority(rt_priority)
    rt = {} if rt_priority is None else {"sim": ["--rt-priority", str(rt_priority)],
                                         "loop": ["--rt-priority", str(rt_priority + 1)]}
    system = System(port or default_port(), out, prefix, rt_priority=rt_priority)
    system.add("router", "services.bus.router", ["--listen", system.endpoint] + rt.get("loop", []), bus=False)
    sim_args = ["--robots", str(robots), "--mode", mode, "--falls", falls, "--seed", str(seed), "--profile", profile]
    if scenario:
        sim_args += ["--scenario", scenario]
    if truth_detail:
        sim_args.append("--truth-detail")
    if not pipeline:
        sim_args.append("--no-pipeline")
    sim_args += rt.get("sim", [])
    for name, shard in _sim_names(sim_processes):
        system.add(name, "services.simulator_service", sim_args + ["--shard", shard, "--stats", str(out / f"{name}_stats.json")])
    if controllers:
        for i in range(robots):
            r = f"r{i + 1}"
            args = ["--robot", r, "--stats", str(out / f"ctl-{r}_stats.json")] + (["--ablate", ",".join(ablate)] if ablate else [])
            args += rt.get("loop", [])
            system.add(f"ctl-{r}", "services.controller_service", args)
    if supervisor:
        system.add("supervisor", "services.supervisor_service", ["--rules", rules, "--summary", str(out / "supervisor.json")])
    if monitor or record or foxglove_port is not None:
        args = ["--every", "5"]
        if record:
            args += ["--record", str(out / "recording.mcap")]
        if foxglove_port is not None:
            args += ["--foxglove-port", str(foxglove_port)]
        system.add("monitor", "services.monitor_service", args, log=not monitor)
    return system


def check_rt_priority(n: int | None) -> None:
    """None, or a SCHED_FIFO priority that leaves room for the controllers' N + 1; raises ValueError."""
    top = zs.RT_PRIORITIES.stop - 2
    if n is not None and not zs.RT_PRIORITIES.start <= n <= top:
        raise ValueError(f"--rt-priority {n}: choose {zs.RT_PRIORITIES.start}..{top} (the controllers and the router "
                         "run at N + 1), or 0 for normal scheduling")


def rt_from_cli(n: int, mode: str = "realtime") -> int | None:
    """The CLI's --rt-priority (0: off) as `build` takes it; lockstep waits on every answer, so
    priority buys it nothing and it runs at normal priority."""
    return None if n == 0 or mode != "realtime" else n


def check_sim_processes(k: int, robots: int) -> None:
    """1..robots simulator processes (at most one per robot); raises ValueError."""
    if not 1 <= k <= robots:
        raise ValueError(f"--sim-processes {k}: choose 1..{robots} (at most one per robot)")


def _sim_names(k: int) -> list[tuple[str, str]]:
    """(service name, shard) of k simulator processes: "sim" alone, else sim-1..sim-k."""
    return [("sim", "0/1")] if k == 1 else [(f"sim-{i + 1}", f"{i}/{k}") for i in range(k)]


def is_sim(name: str) -> bool:
    """Whether a service of the system is one of its simulator processes (`_sim_names`)."""
    return name == "sim" or name.startswith("sim-")


def merge_sim_stats(parts: list[dict]) -> dict:
    """One simulator's counters from those of several processes: counts add, the per-robot entries
    join, and the latency percentiles are taken again over every process's raw samples."""
    from .simulator_service import _pct

    out = {"mode": next((p.get("mode") for p in parts if p.get("mode")), None), "robots": {},
           "drops": {"dropped": 0}}
    for key in ("frames", "late_frames", "missed_requests", "lost_frames"):
        out[key] = sum(p.get(key) or 0 for p in parts)
    samples = []
    for p in parts:
        out["robots"].update(p.get("robots") or {})
        out["drops"]["dropped"] += (p.get("drops") or {}).get("dropped") or 0
        samples += p.get("latency_samples_ms") or []
    frames = out["frames"]
    out["late_share"] = round((out["late_frames"] + out["missed_requests"]) / frames, 6) if frames else None
    out["lost_share"] = round(out["lost_frames"] / frames, 6) if frames else None
    out["latency_ms"] = _pct(samples)
    return out


def cpu_seconds(pid: int) -> float | None:
    """User plus system CPU seconds of a running process so far (Linux /proc; None elsewhere or
    once it has gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


class CpuWindow:
    """Each service's share of a core between `begin()` and `end()`: what the machine's cores are
    spent on, so a run that falls behind says which process took them. A service restarted in
    between is left out (its counter started again)."""

    def __init__(self) -> None:
        self.t0: float | None = None
        self.start: dict[str, tuple[int, float]] = {}
        self.share: dict[str, float] = {}
        self.window_s: float | None = None
        self.scheduling: dict[str, str] = {}

    def begin(self, system: System) -> None:
        self.t0 = time.monotonic()
        self.start = {s.name: (s.proc.pid, c) for s in system.services
                      if s.proc is not None and (c := cpu_seconds(s.proc.pid)) is not None}
        self.scheduling = {name: zs.scheduling(pid) for name, (pid, _) in self.start.items()}

    def end(self, system: System) -> None:
        if self.t0 is None:
            return
        self.window_s = time.monotonic() - self.t0
        for s in system.services:
            pid, c0 = self.start.get(s.name, (None, None))
            c1 = cpu_seconds(pid) if s.proc is not None and s.proc.pid == pid else None
            if c1 is not None and self.window_s > 0:
                self.share[s.name] = round((c1 - c0) / self.window_s, 3)

    def summary(self) -> dict | None:
        if not self.share:
            return None
        return {"window_s": round(self.window_s, 1), "share_of_a_core": self.share,
                "total_cores": round(sum(self.share.values()), 2), "cores": os.cpu_count(),
                "scheduling": self.scheduling}


def format_cpu(cpu: dict | None) -> str | None:
    """One line: each service's share of a core, busiest first, and the sum against the cores."""
    if not cpu:
        return None
    parts = ", ".join(f"{k} {v:.2f}" for k, v in sorted(cpu["share_of_a_core"].items(), key=lambda kv: -kv[1]))
    fifo = ", ".join(f"{k} {v.split()[1]}" for k, v in sorted((cpu.get("scheduling") or {}).items()) if v.startswith("fifo"))
    return (f"{parts}; {cpu['total_cores']:.2f} of {cpu['cores']} cores over {cpu['window_s']:g} s"
            + (f"; SCHED_FIFO: {fifo}" if fifo else ""))


def summarize(system: System, seconds: float, cpu: CpuWindow | None = None) -> dict:
    out = system.out

    def load(name):
        p = out / name
        return json.loads(p.read_text()) if p.exists() else None

    parts = [load(f"{s.name}_stats.json") for s in system.services if is_sim(s.name)]
    parts = [p for p in parts if p]
    sim = merge_sim_stats(parts) if parts else {}
    sup = load("supervisor.json") or {}
    return {
        "seconds": round(seconds, 1),
        "rules": sup.get("rules"),
        "robots": sup.get("robots", {}),
        "team_penalties": sup.get("team_penalties"),
        "loop": {"latency_ms": sim.get("latency_ms"), "late_frames": sim.get("late_frames"),
                 "missed_requests": sim.get("missed_requests"), "late_share": sim.get("late_share"),
                 "lost_frames": sim.get("lost_frames"), "lost_share": sim.get("lost_share"),
                 "frames": sim.get("frames"), "mode": sim.get("mode"), "sim_processes": len(parts) or None,
                 "per_robot": {k: {"latency_ms": v["latency_ms"], "late_frames": v["late_frames"],
                                   "missed_requests": v["missed_requests"], "lost_frames": v.get("lost_frames"),
                                   "pushes": v["pushes"],
                                   "first_late": v.get("first_late"), "latency_split_ms": v.get("latency_split_ms"),
                                   "late_answers": v.get("late_answers")}
                               for k, v in sim.get("robots", {}).items()}},
        "controllers": {s.name: load(f"{s.name}_stats.json") for s in system.services if s.name.startswith("ctl-")},
        "dropped_messages": {"sim": (sim.get("drops") or {}).get("dropped"), "supervisor": sup.get("dropped")},
        "restarts": {s.name: s.restarts for s in system.services if s.restarts},
        "refused": system.refused,
        "cpu": cpu.summary() if cpu is not None else None,
        "rt_priority": system.rt_priority,
        "recording": str(out / "recording.mcap") if (out / "recording.mcap").exists() else None,
    }


RECORDING_HINT = "open it in Foxglove; a 3D panel on /nao/<robot>/scene shows the robots"


def report(summary: dict) -> list[str]:
    """The run in a few lines (the summary JSON holds the rest): per robot its falls, get-ups and
    attempts as the supervisor judged them from ground truth; the loop's latency and lost frames;
    each service's CPU; why frames were lost, if many were; restarted services."""
    lines = ["per robot (judged by the supervisor from the simulator's ground truth):"]
    for name, r in summary["robots"].items():
        lines.append(f"  {name}: falls {r['falls']}, get-ups {r['getups']}, stood {r['successes']}; {_attempts(r)}; "
                     f"times to start {r['times_to_start_s']} s, to stand {r['times_to_stand_s']} s, "
                     f"penalties {len(r['penalties'])}{_open_fall(r.get('state'))}")
    if not summary["robots"]:
        lines.append("  none: the supervisor reported no robots")
    loop = summary["loop"]
    lat = loop.get("latency_ms") or {}
    lines.append(f"loop latency p50 {lat.get('p50')} ms, p99 {lat.get('p99')} ms, max {lat.get('max')} ms; "
                 f"late frames {loop.get('late_frames')}, missed requests {loop.get('missed_requests')} of "
                 f"{loop.get('frames')} (frames lost either way: {loop.get('lost_frames')})")
    cpu = format_cpu(summary.get("cpu"))
    if cpu:
        lines.append(f"CPU, share of a core: {cpu}")
    refused = rt_refused(summary)
    if refused:
        lines.append(refused)
    hint = overload_hint(summary)
    if hint:
        lines.append(hint)
    if summary.get("restarts"):
        lines.append(f"restarted services: {summary['restarts']}")
    if summary.get("refused"):
        lines.append(f"refused their arguments (not restarted): {', '.join(summary['refused'])}")
    return lines


def _attempts(r: dict) -> str:
    """Per attempt as well as per get-up: a retry that hides a failed attempt is still a failure."""
    if r.get("attempts_finished") is None:
        return "attempts not reported"
    return f"attempts {r['attempts_stood']}/{r['attempts_finished']} stood ({r['first_attempt_successes']} on the first)"


def _open_fall(state: str | None) -> str:
    """A fall the run's end cut short is neither a success nor a failure: say so beside the counts."""
    return {"getting_up": " (the last fall: still getting up at the end)",
            "fallen": " (the last fall: still down at the end)"}.get(state or "", "")


LOST_HINT_SHARE = 0.01  # a real-time run that lost this share of frames or more says why and what to do


def overload_hint(summary: dict) -> str | None:
    """One line when a real-time run lost 1 % of its frames or more: the machine did not keep up
    (with how busy its cores were), what that does to the trials, and what to run instead. None
    for a run that kept up, or in lockstep (where no frame is lost to time)."""
    loop = summary.get("loop") or {}
    share = loop.get("lost_share")
    if loop.get("mode") == "lockstep" or share is None or share < LOST_HINT_SHARE:
        return None
    cpu = summary.get("cpu") or {}
    busy = (f" with {cpu['total_cores']:.2f} of {cpu['cores']} cores busy"
            if cpu.get("total_cores") is not None and cpu.get("cores") else "")
    robots = len(loop.get("per_robot") or {})
    more = (" or more --sim-processes" if robots and (loop.get("sim_processes") or 1) < min(robots, os.cpu_count() or 1)
            else "")
    rt = "" if _fifo(summary) else ", real-time priority (--rt-priority, where permitted)"
    return (f"{100 * share:.1f} % of the frames were lost: this machine did not keep up in real time{busy}. "
            f"A lost frame was sent late or answered too late, and the robot ran on the request before "
            f"(as a NAO's DCM keeps its last command); the get-ups are still judged from ground truth. "
            f"For trials the machine cannot touch use --mode lockstep; for real time, fewer robots{more}{rt}")


def _fifo(summary: dict) -> list[str]:
    """The services that ran under SCHED_FIFO."""
    return [k for k, v in ((summary.get("cpu") or {}).get("scheduling") or {}).items() if v.startswith("fifo")]


def rt_refused(summary: dict) -> str | None:
    """One line when real-time priority was asked for and no service got it."""
    rt, sched = summary.get("rt_priority"), (summary.get("cpu") or {}).get("scheduling")
    if rt is None or not sched or _fifo(summary):
        return None
    return f"--rt-priority {rt}: not permitted here (needs root, CAP_SYS_NICE or RLIMIT_RTPRIO), so the loop ran at normal priority"


CPU_FROM_S = 5.0  # the services load and connect first; their CPU is counted from then on


def run(system: System, duration: float | None, quiet: bool = False) -> dict:
    stop = {"flag": False}
    cpu = CpuWindow()

    def handler(*_):
        stop["flag"] = True

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    t0 = time.monotonic()
    reported: set[str] = set()
    try:
        system.start()
        while not stop["flag"] and (duration is None or time.monotonic() - t0 < duration):
            time.sleep(0.2)
            if cpu.t0 is None and time.monotonic() - t0 >= CPU_FROM_S:
                cpu.begin(system)
            for name in system.watch():
                if not quiet:
                    print(f"up: {name} exited unexpectedly; restarted", flush=True)
            for name in set(system.refused) - reported:
                reported.add(name)
                if not quiet:
                    print(f"up: {name} refused its arguments (exit {USAGE_EXIT}, its error above "
                          f"or in its log); not restarted", flush=True)
    finally:
        cpu.end(system)
        system.stop()
        for s, h in old.items():
            signal.signal(s, h)
    return summarize(system, time.monotonic() - t0, cpu)
