"""The simulator's sensor-to-request latency and its split at the controller's send time
(services/simulator_service.py), driven with synthetic samples: no bus, no physics."""
from __future__ import annotations

import numpy as np

from getup_core.messages import N_MOTORS, JointRequest
from services.bus import wire
from services.motion_loader import limits
from services.sim.factory import TrialSpec
from services.simulator_service import SimulatorService
from tests.bus_helpers import Sample

MS = 1_000_000  # ns


def service():
    svc = SimulatorService(None, {"r1": TrialSpec("front", 1, "none")})
    svc._limits = limits()
    return svc, svc.robots["r1"]


def answer(frame: int, sent_ns: int | None) -> Sample:
    req = JointRequest(np.zeros(N_MOTORS), np.ones(N_MOTORS), frame=frame)
    return Sample(wire.encode("joint_request", req), None if sent_ns is None else wire.attachment(5, sent_ns))


def test_split_adds_up_and_only_the_first_answer_is_timed(monkeypatch):
    svc, r = service()
    t0 = 10_000 * MS
    r.frame_no, r.pub_ns[7] = 7, t0
    cb = svc._on_request(r)
    clock = iter([t0 + 3 * MS, t0 + 5 * MS])
    monkeypatch.setattr("services.simulator_service.time.monotonic_ns", lambda: next(clock))
    cb(answer(7, t0 + 2 * MS))  # sent 2 ms after the frame, received 1 ms later
    cb(answer(7, t0 + 4 * MS))  # a second answer to the same frame is not timed again
    assert r.latencies_ms == [3.0] and r.out_ms == [2.0] and r.back_ms == [1.0]
    s = svc.stats()["robots"]["r1"]["latency_split_ms"]
    assert s["frame_to_request_send"]["p50"] == 2.0 and s["request_send_to_receipt"]["max"] == 1.0


def test_a_send_time_outside_the_loop_or_missing_is_not_split(monkeypatch):
    """A controller on another clock (or none): the total is timed, the split is not invented."""
    svc, r = service()
    t0 = 10_000 * MS
    cb = svc._on_request(r)
    monkeypatch.setattr("services.simulator_service.time.monotonic_ns", lambda: t0 + 3 * MS)
    for frame, sent in ((1, t0 - MS), (2, t0 + 4 * MS), (3, None)):
        r.frame_no, r.pub_ns[frame] = frame, t0
        r.answered.clear()
        cb(answer(frame, sent))
    assert r.latencies_ms == [3.0, 3.0, 3.0] and r.out_ms == [] and r.back_ms == []


def test_late_answers_are_listed_with_their_split(monkeypatch):
    svc, r = service()
    t0 = 10_000 * MS
    r.pub_ns[4], r.frame_no = t0, 5  # frame 5 is out already: the answer to 4 comes after its tick
    monkeypatch.setattr("services.simulator_service.time.monotonic_ns", lambda: t0 + 12 * MS)
    svc._on_request(r)(answer(4, t0 + 9 * MS))
    assert r.late_answers == [(4, 12.0, 9.0, 3.0)] and r.latencies_ms == []
    assert r.request.frame == 4  # still the newest request: it runs if nothing better arrives


def test_a_frame_both_late_and_unanswered_is_lost_once():
    """late_share adds late frames and missed requests (one frame can be both); lost_frames counts
    each frame once, so lost_share never exceeds 1."""
    from services.simulator_service import _count_loss

    svc, r = service()
    for frame, late, missed in ((1, True, False), (2, True, True), (3, False, True), (4, False, False)):
        r.frames = frame  # after publishing it; missed is seen at the next tick, before the next frame
        if late:
            _count_loss(r, "late", t0=0.0)
        if missed:
            _count_loss(r, "missed", t0=0.0)
    s = svc.stats()
    assert (s["late_frames"], s["missed_requests"], s["lost_frames"]) == (2, 2, 3)
    assert s["late_share"] == 1.0 and s["lost_share"] == 0.75
    assert s["robots"]["r1"]["lost_frames"] == 3
    assert [kind for _, kind, *_ in r.late_at] == ["late", "late", "missed", "missed"]


def test_shards_split_the_robots_and_keep_their_specs():
    from services.simulator_service import parse_shard, robot_specs

    whole = robot_specs(5, None, "lab", 40)
    parts = [robot_specs(5, None, "lab", 40, shard=(i, 2)) for i in range(2)]
    assert list(parts[0]) == ["r1", "r3", "r5"] and list(parts[1]) == ["r2", "r4"]
    assert {**parts[0], **parts[1]} == whole  # the same seed, scenario and profile per robot
    assert parse_shard("1/3", 5) == (1, 3)
    for bad in ("2/2", "1", "a/b", "0/6", "-1/2"):
        try:
            parse_shard(bad, 5)
        except ValueError as e:
            assert bad in str(e)
        else:
            raise AssertionError(bad)


def test_the_shards_counters_add_and_their_latencies_pool():
    from services.up import merge_sim_stats

    a = {"mode": "realtime", "frames": 100, "late_frames": 1, "missed_requests": 2, "lost_frames": 2,
         "robots": {"r1": {}}, "drops": {"dropped": 1}, "latency_samples_ms": [1.0] * 99 + [50.0]}
    b = {"mode": "realtime", "frames": 100, "late_frames": 0, "missed_requests": 0, "lost_frames": 0,
         "robots": {"r2": {}}, "drops": {"dropped": 0}, "latency_samples_ms": [2.0] * 100}
    m = merge_sim_stats([a, b])
    assert m["frames"] == 200 and m["lost_frames"] == 2 and m["lost_share"] == 0.01
    assert m["late_share"] == 0.015 and m["drops"]["dropped"] == 1 and set(m["robots"]) == {"r1", "r2"}
    assert m["latency_ms"]["n"] == 200 and m["latency_ms"]["max"] == 50.0 and m["latency_ms"]["p50"] == 2.0


def test_the_system_starts_one_simulator_per_shard_and_stops_them_first(tmp_path, monkeypatch):
    from services import up

    one = up.build(3, tmp_path, port=7999, monitor=False, record=False)
    assert [s.name for s in one.services if s.name.startswith("sim")] == ["sim"]
    sys3 = up.build(3, tmp_path, port=7999, monitor=False, record=False, sim_processes=2)
    sims = [s for s in sys3.services if s.name.startswith("sim")]
    assert [s.name for s in sims] == ["sim-1", "sim-2"]
    assert [s.argv[s.argv.index("--shard") + 1] for s in sims] == ["0/2", "1/2"]
    assert all(s.argv[s.argv.index("--robots") + 1] == "3" for s in sims)
    assert len({s.argv[s.argv.index("--stats") + 1] for s in sims}) == 2  # each its own counters
    stopped = []
    monkeypatch.setattr(up.Service, "stop", lambda self, timeout=8.0: stopped.append(self.name))
    sys3.stop()
    assert stopped[:2] == ["sim-1", "sim-2"] and stopped[-1] == "router"  # no frames once the controllers go
    try:
        up.build(2, tmp_path, port=7999, sim_processes=3)
    except ValueError as e:
        assert "--sim-processes 3" in str(e)
    else:
        raise AssertionError("3 simulator processes for 2 robots")


def test_each_shard_ticks_in_its_own_part_of_the_frame():
    from services.simulator_service import FRAME_SECONDS

    for k in (2, 3):
        ticks = []
        for i in range(k):
            svc = SimulatorService(None, {}, shard=(i, k))
            t = svc._phase(1234.5678)
            assert 1234.5678 <= t < 1234.5678 + FRAME_SECONDS
            ticks.append(t % FRAME_SECONDS)
        gaps = sorted(ticks)
        gaps = [(b - a) for a, b in zip(gaps, gaps[1:] + [gaps[0] + FRAME_SECONDS])]
        assert np.allclose(gaps, FRAME_SECONDS / k, atol=1e-6)  # evenly spread over the frame
    one = SimulatorService(None, {})
    assert one._phase(1234.5678) == 1234.5678  # one process keeps its own clock
