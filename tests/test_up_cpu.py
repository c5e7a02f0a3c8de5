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
