"""`bench loop --capacity`: robots are added one at a time until a run misses the target, and
the answer is the last count that met it (the runs themselves are benchmarks, not tests)."""
from __future__ import annotations

from services import bench_loop


def test_capacity_stops_at_the_first_run_that_misses_the_target(monkeypatch):
    shares = {1: 0.0, 2: 0.0004, 3: 0.02, 4: 0.0}
    calls = []

    def fake_run(robots, seconds, seed=0, sim_processes=1, pipeline=True, rt_priority=None):
        calls.append((robots, sim_processes))
        assert rt_priority == rt, "every run at the priority asked for"
        return {"robots": robots, "sim_processes": sim_processes, "frames": 100 * robots, "seconds": seconds,
                "latency_ms": {"p50": 1.0, "p99": 2.0}, "late_frames": 0, "missed_requests": 0, "lost_frames": 0,
                "late_share": shares[robots], "lost_share": shares[robots], "cpu": None,
                "reference_loop_ms": {"before": 60, "after": 61}, "wall_s": seconds, "host": {"cpus": 2},
                "machine_stalls": {"count": 0}}

    monkeypatch.setattr(bench_loop, "run", fake_run)
    lines = []
    rt = 10
    out = bench_loop.capacity(6, 5.0, sim_processes=2, progress=lines.append, rt_priority=10)
    assert out["rt_priority"] == 10
    assert out["robots_in_real_time"] == 2
    assert calls == [(1, 1), (2, 2), (3, 2)], "never more processes than robots; stops after the miss"
    assert [r["met"] for r in out["runs"]] == [True, True, False]
    assert len(lines) == 3 and "misses the target" in lines[-1] and "misses" not in lines[0]
    shares[1] = 0.001  # exactly the target is a miss: it asks for less than 0.1 %
    calls.clear()
    rt = None
    assert bench_loop.capacity(6, 5.0)["robots_in_real_time"] == 0 and calls == [(1, 1)]
