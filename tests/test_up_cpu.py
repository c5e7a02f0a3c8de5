"""`up`'s CPU window: each service's share of a core, so a run that falls behind says which
process took the cores (Linux /proc)."""
from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from services import up

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")

BURN = "import time\nt = time.process_time()\nwhile time.process_time() - t < 1.5: pass\ntime.sleep(30)"


def test_a_busy_service_shows_its_share_and_an_idle_one_almost_none(tmp_path):
    system = up.System(0, tmp_path)
    busy = system.add("busy", "x", [], log=False, bus=False)
    idle = system.add("idle", "x", [], log=False, bus=False)
    gone = system.add("restarted", "x", [], log=False, bus=False)
    busy.proc = subprocess.Popen([sys.executable, "-c", BURN])
    idle.proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    gone.proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        time.sleep(0.3)
        cpu = up.CpuWindow()
        cpu.begin(system)
        gone.proc.kill()
        gone.proc.wait()
        gone.proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])  # a new pid
        time.sleep(2.0)
        cpu.end(system)
        out = cpu.summary()
        share = out["share_of_a_core"]
        assert set(share) == {"busy", "idle"}, "a service restarted in the window is left out"
        assert share["busy"] > 0.3 and share["idle"] < 0.05
        assert out["total_cores"] == pytest.approx(share["busy"] + share["idle"], abs=0.01)
        line = up.format_cpu(out)
        assert line.startswith("busy ") and line.endswith(f"of {out['cores']} cores over {out['window_s']:g} s")
    finally:
        for s in (busy, idle, gone):
            s.proc.kill()
            s.proc.wait()


def test_no_window_no_figure():
    cpu = up.CpuWindow()
    cpu.end(up.System(0, None))
    assert cpu.summary() is None and up.format_cpu(None) is None
    assert up.cpu_seconds(2 ** 22 + 12345) is None  # no such process


def test_bench_loop_headline_names_the_figures_of_its_json():
    from services.bench_loop import headline

    out = {"robots": 2, "sim_processes": 2, "frames": 4000, "seconds": 20, "latency_ms": {"p50": 1.5, "p99": 5.2},
           "late_frames": 3, "missed_requests": 29, "lost_frames": 29, "lost_share": 0.00724,
           "cpu": {"window_s": 18.0, "share_of_a_core": {"sim-1": 0.42, "ctl-r1": 0.12}, "total_cores": 0.54, "cores": 2}}
    line = headline(out)
    assert line.startswith("bench loop: 2 robot(s) in 2 simulator process(es), 4000 frames in a 20 s run")
    assert "p50 1.5 / p99 5.2 ms" in line and "lost 29 (0.72 %)" in line
    assert line.endswith("CPU sim-1 0.42, ctl-r1 0.12; 0.54 of 2 cores over 18 s")
    assert "CPU" not in headline(dict(out, cpu=None))


def test_a_run_that_lost_frames_says_why_and_what_to_run_instead():
    cpu = {"total_cores": 1.68, "cores": 2, "window_s": 55.0, "share_of_a_core": {"sim-1": 0.5}}
    lossy = {"loop": {"mode": "realtime", "lost_share": 0.219}, "cpu": cpu}
    hint = up.overload_hint(lossy)
    assert hint.startswith("21.9 % of the frames were lost") and "1.68 of 2 cores busy" in hint
    assert "--mode lockstep" in hint and "\n" not in hint
    assert "--sim-processes" not in hint, "no robots listed: nothing to spread"
    two = {"loop": {"mode": "realtime", "lost_share": 0.05, "sim_processes": 1, "per_robot": {"r1": {}, "r2": {}}}}
    assert ("more --sim-processes" in up.overload_hint(two)) == ((os.cpu_count() or 1) >= 2)
    two["loop"]["sim_processes"] = 2
    assert "--sim-processes" not in up.overload_hint(two), "already one process per robot"
    assert up.overload_hint({"loop": {"mode": "realtime", "lost_share": 0.003}, "cpu": cpu}) is None, "below 1 %: silent"
    assert up.overload_hint({"loop": {"mode": "lockstep", "lost_share": 0.5}}) is None, "lockstep loses no frame to time"
    assert up.overload_hint({"loop": {"mode": "realtime", "lost_share": None}}) is None, "no simulator stats"
    assert "cores busy" not in up.overload_hint({"loop": {"mode": "realtime", "lost_share": 0.05}, "cpu": None})


def test_up_passes_the_ablation_to_every_controller_and_to_nothing_else(tmp_path):
    system = up.build(2, tmp_path, port=up.free_port(), ablate=("balancer", "conditions"))
    for s in system.services:
        argv = " ".join(s.argv)
        assert ("--ablate balancer,conditions" in argv) == s.name.startswith("ctl-"), s.name
    plain = up.build(1, tmp_path, port=up.free_port())
    assert not any("--ablate" in s.argv for s in plain.services)


def test_up_runs_the_loop_under_sched_fifo_and_the_observers_at_normal_priority(tmp_path):
    """--rt-priority N: the simulators at N, the controllers and the router one above (so that
    answering a frame preempts stepping the next), the supervisor and the monitor untouched."""
    system = up.build(2, tmp_path, port=up.free_port(), sim_processes=2, rt_priority=10)
    got = {}
    for s in system.services:
        a = s.argv
        got[s.name] = a[a.index("--rt-priority") + 1] if "--rt-priority" in a else None
    assert got == {"router": "11", "sim-1": "10", "sim-2": "10", "ctl-r1": "11", "ctl-r2": "11",
                   "supervisor": None, "monitor": None}, got
    assert not any("--rt-priority" in s.argv for s in up.build(1, tmp_path, port=up.free_port()).services)
    with pytest.raises(ValueError, match=r"^--rt-priority 97: choose 1..96"):
        up.build(1, tmp_path, port=up.free_port(), rt_priority=97)


def test_the_report_says_when_real_time_priority_was_refused_and_the_hint_offers_it_when_off():
    from services import cli

    assert cli.DEFAULT_RT_PRIORITY == up.DEFAULT_RT_PRIORITY
    assert up.rt_from_cli(0) is None and up.rt_from_cli(10) == 10 and up.rt_from_cli(10, "lockstep") is None
    normal = {"share_of_a_core": {"sim": 0.5}, "total_cores": 0.5, "cores": 2, "window_s": 50,
              "scheduling": {"sim": "normal", "ctl-r1": "normal"}}
    fifo = dict(normal, scheduling={"sim": "fifo 10", "ctl-r1": "fifo 11"})
    assert up.rt_refused({"rt_priority": 10, "cpu": normal}).startswith("--rt-priority 10: not permitted here")
    assert up.rt_refused({"rt_priority": 10, "cpu": fifo}) is None
    assert up.rt_refused({"rt_priority": None, "cpu": normal}) is None, "not asked for"
    assert up.format_cpu(fifo).endswith("; SCHED_FIFO: ctl-r1 11, sim 10") and "FIFO" not in up.format_cpu(normal)
    lossy = {"mode": "realtime", "lost_share": 0.05}
    assert "--rt-priority" in up.overload_hint({"loop": lossy, "cpu": normal})
    assert "--rt-priority" not in up.overload_hint({"loop": lossy, "cpu": fifo}), "it had it: no use offering it"
    lines = up.report({"robots": {}, "loop": {}, "cpu": normal, "rt_priority": 10})
    assert any(line.startswith("--rt-priority 10: not permitted") for line in lines)


PROBE = """
import json, os, threading
from services.bus.session import realtime
said = realtime(5)
seen = {}
t = threading.Thread(target=lambda: seen.update(fifo=os.sched_getscheduler(threading.get_native_id()) == os.SCHED_FIFO))
t.start(); t.join()
print(json.dumps({"said": said, "process_fifo": os.sched_getscheduler(0) == os.SCHED_FIFO,
                  "priority": os.sched_getparam(0).sched_priority, "thread_fifo": seen["fifo"]}))
"""


def test_realtime_sets_sched_fifo_for_the_process_and_the_threads_it_starts_or_says_it_cannot():
    """What the kernel reports is what `realtime` says, and a thread started after it (as Zenoh's
    are, the session opening after it) runs under the same policy. Where the process may not, it
    runs at normal priority and says so; that path is forced below, so both are exercised."""
    r = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=60,
                       cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    assert r.returncode == 0, r.stderr
    import json

    d = json.loads(r.stdout)
    if d["process_fifo"]:
        assert d["said"] == "fifo 5" and d["priority"] == 5 and d["thread_fifo"]
    else:
        assert d["said"] == "normal" and "--rt-priority 5: not permitted" in r.stderr
        assert not d["thread_fifo"]


def test_realtime_not_permitted_is_one_line_and_normal_priority(monkeypatch, caplog):
    from services.bus import session as zs

    def refuse(*_):
        raise PermissionError("Operation not permitted")

    monkeypatch.setattr(zs.os, "sched_setscheduler", refuse)
    with caplog.at_level("WARNING", logger="nao.session"):
        assert zs.realtime(7) == zs.scheduling()
    assert [r.getMessage() for r in caplog.records] == [
        "--rt-priority 7: not permitted (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of 7); running at normal priority"]
    assert zs.realtime(None) == zs.scheduling(), "no priority asked: nothing changes"
    with pytest.raises(ValueError, match=r"^--rt-priority 0: choose 1..97$"):
        zs.realtime(0)
