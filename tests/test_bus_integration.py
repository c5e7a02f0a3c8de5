"""Integration tests over real Zenoh sessions on loopback: separate processes (router, simulator,
controllers, supervisor, monitor), each test with its own router on a free port, every wait
bounded. Success is read from the simulator's ground truth, through the supervisor."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import msgpack
import numpy as np
import pytest

from getup_core.messages import Status
from services.bus import wire
from services.bus.keys import Keys
from services.engine_setup import load_engine
from services.loop import trial_loop
from services.robot import SimRobot
from services.sim.factory import TrialSpec
from tests.bus_helpers import Collector, Sample, start_all, stats, system

K = Keys()
SIM = "services.simulator_service"
CTL = "services.controller_service"
SUP = "services.supervisor_service"
MON = "services.monitor_service"


def count(ev, kind) -> int:
    return sum(1 for _, m in ev.items if m.kind == kind)


def wait_count(ev, kind, n, timeout) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if count(ev, kind) >= n:
            return True
        time.sleep(0.05)
    return False


def one_robot(scenario: str, seed: int) -> list:
    """Simulator with one robot, its controller, and the supervisor under the current rules."""
    return [("sim", SIM, ["--robots", "1", "--scenario", scenario, "--seed", str(seed)]),
            ("ctl-r1", CTL, ["--robot", "r1"]), ("supervisor", SUP, ["--rules", "spl2024"])]


def events(session, robot="r1"):
    return Collector(session, K.events(robot), "supervisor_event")


def test_a_robot_falls_and_stands_via_the_bus(tmp_path):
    with system(tmp_path, one_robot("fall-front", 3)) as (s, session):
        ev = events(session)
        start_all(s)
        assert ev.wait_for(lambda m: m.kind == "fall", 30), "the push at 0.3 s topples the standing robot"
        assert ev.wait_for(lambda m: m.kind == "started", 10)
        got = ev.wait_for(lambda m: m.kind == "stood", 25)
        assert got, [m.kind for _, m in ev.items]
        assert not [m for _, m in ev.items if m.kind == "penalty"]


def _truths_in_process(spec, frames):
    engine = load_engine()
    out = []

    def observe(k, frame, req, status, gt):
        out.append(gt)
        return False

    trial_loop(SimRobot(), spec, engine.step, frames, observe)
    return out


def _truths_over_the_bus(tmp_path, services, robot: str, frames: int) -> dict:
    """The robot's ground truth per frame from services run in lockstep until frame `frames` + 1."""
    with system(tmp_path, services) as (s, session):
        truths = Collector(session, K.truth(robot), "ground_truth")
        time.sleep(0.3)
        start_all(s)
        assert truths.wait_for(lambda m: m.frame >= frames + 1, 60), "lockstep stalled"
        bus = {}
        for _, m in truths.items:
            bus.setdefault(m.frame, m)  # republished frames are identical; keep the first
    return bus


def test_lockstep_over_the_bus_equals_in_process(tmp_path):
    """The controller service and the simulator service in lockstep give the in-process trajectory bit for bit."""
    frames = 250
    spec = TrialSpec(scenario="back", seed=11)
    services = [("sim", SIM, ["--robots", "1", "--scenario", "back", "--seed", "11", "--mode", "lockstep"]),
                ("ctl-r1", CTL, ["--robot", "r1"])]
    bus = _truths_over_the_bus(tmp_path, services, "r1", frames)
    local = _truths_in_process(spec, frames)
    assert sorted(bus)[:3] == [1, 2, 3]
    for gt in local:
        b = bus[gt.frame]
        assert np.array_equal(b.torso_position, gt.torso_position), f"frame {gt.frame} differs"
        assert np.array_equal(b.torso_quaternion, gt.torso_quaternion)


def test_a_robot_in_a_second_simulator_process_is_the_same_robot(tmp_path):
    """Two simulator processes (--shard 0/2 and 1/2) over two robots, in lockstep: r2 runs in the
    second process and is bit for bit the robot it is in one process and in-process (back, seed
    10 + 1)."""
    frames = 150
    sims = [(f"sim-{i + 1}", SIM, ["--robots", "2", "--seed", "10", "--mode", "lockstep", "--shard", f"{i}/2"])
            for i in range(2)]
    services = sims + [("ctl-r1", CTL, ["--robot", "r1"]), ("ctl-r2", CTL, ["--robot", "r2"])]
    bus = _truths_over_the_bus(tmp_path, services, "r2", frames)
    for gt in _truths_in_process(TrialSpec(scenario="back", seed=11), frames):
        assert np.array_equal(bus[gt.frame].torso_position, gt.torso_position), f"frame {gt.frame} differs"


def test_bus_proxy_robot_runs_the_same_trial_loop(tmp_path):
    """BusRobot (the Robot protocol over the bus) under the one trial loop equals SimRobot. The
    lockstep timeout is long (30 s): on a loaded machine a request later than the default 2 s
    counts a miss and runs the last request, and that is a latency figure, not this test's."""
    from services.bus.proxy import BusRobot

    frames = 120
    spec = TrialSpec(scenario="front", seed=4)
    with system(tmp_path, [("sim", SIM, ["--robots", "1", "--mode", "lockstep", "--lockstep-timeout", "30"])]) as (s, session):
        start_all(s)
        time.sleep(1.0)
        robot = BusRobot(session, "r1", timeout=30.0)
        engine = load_engine()
        bus = []
        trial_loop(robot, spec, engine.step, frames, lambda k, f, r, st, gt: bus.append(gt) or False)
        robot.close()
    local = _truths_in_process(spec, frames)
    assert len(bus) == len(local) == frames
    for a, b in zip(bus, local):
        assert np.array_equal(a.torso_position, b.torso_position) and a.frame == b.frame


class _RacySession:
    """A fake Zenoh session for BusRobot.reset: while the reset query is out, a copy of frame 1
    from before the reset (the simulator republishes a waiting robot's frame) arrives on the
    sensors subscriber, then the new frame 1's truth; the reply carries the new frame 1."""

    def __init__(self, stale, new, new_truth):
        self.subs, self.stale, self.new, self.new_truth = {}, stale, new, new_truth

    def declare_publisher(self, key):
        return type("Pub", (), {"put": lambda *a, **k: None, "undeclare": lambda *a: None})()

    def declare_subscriber(self, key, cb):
        self.subs[key] = cb
        return type("Sub", (), {"undeclare": lambda *a: None})()

    def get(self, key, payload=None, timeout=None):
        self.subs[K.sensors("r1")](Sample(wire.encode("sensor_frame", self.stale)))
        self.subs[K.truth("r1")](Sample(wire.encode("ground_truth", self.new_truth)))
        return [Sample(wire.encode("sensor_frame", self.new))]


def test_bus_proxy_reset_returns_the_reset_reply_frame_not_a_stale_republished_copy():
    """The race behind a once-seen divergence of the test above: the stale frame 1 sits in the
    proxy's dict when the new truth 1 arrives. reset must return the reply's frame."""
    from services.bus.proxy import BusRobot
    from tests.helpers import frame, truth

    stale, new = frame(pitch_deg=10, n=1), frame(pitch_deg=-90, n=1)
    gt = truth(t=0.01, height=0.05, pitch_deg=-90, contacts=(), n=1)
    robot = BusRobot(_RacySession(stale, new, gt), "r1", timeout=1.0)
    first = robot.reset(TrialSpec(scenario="back", seed=4))
    assert first.torso_pitch == new.torso_pitch and robot.frame_no == 1
    assert robot.truth().frame == 1


def test_rules_over_the_bus_start_penalty_attempt_penalty_and_return(tmp_path):
    """r1 has no controller: the 5 s start rule removes it; after the (shortened) removal the
    simulator puts it back standing. r2's 'controller' reports two attempts and gives up: the
    attempt rule removes it."""
    services = [("sim", SIM, ["--robots", "2", "--scenario", "back"]),
                ("supervisor", SUP, ["--rules", "spl2024", "--penalty-s", "2"])]
    with system(tmp_path, services) as (s, session):
        ev1, ev2 = events(session, "r1"), events(session, "r2")
        truth1 = Collector(session, K.truth("r1"), "ground_truth")
        start_all(s)
        status = session.declare_publisher(K.status("r2"))

        def say(state, attempt, seconds):
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                status.put(wire.encode("getup_status", Status(state=state, attempt=attempt)))
                time.sleep(0.02)

        assert ev2.wait_for(lambda m: m.kind == "fall", 20)
        say("getting_up", 1, 1.0)
        say("getting_up", 2, 1.0)
        say("help", 2, 0.5)
        got = ev2.wait_for(lambda m: m.kind == "penalty", 5)
        assert got and "2 failed attempts" in got[1].detail, [m.kind for _, m in ev2.items]
        got = ev1.wait_for(lambda m: m.kind == "penalty", 15)
        assert got and "within 5 s" in got[1].detail
        t_pen = got[1].time
        assert t_pen > 5.0, "not before 5 s after rest"
        back = ev1.wait_for(lambda m: m.kind == "returned", 10)
        assert back, "the removal of 2 s ends"
        t_back = back[0]
        stand = truth1.wait_for(lambda m: m.torso_position[2] > 0.28 and abs(m.torso_pitch) < 0.2, 10)
        assert stand and stand[0] >= t_back - 0.5, "the simulator put r1 back standing"


def test_killed_controller_seen_within_100_ms_and_a_new_one_takes_over(tmp_path):
    with system(tmp_path, one_robot("back", 2)) as (s, session):
        ev = events(session)
        start_all(s)
        assert ev.wait_for(lambda m: m.kind == "attempt", 30), "the controller started a get-up"
        time.sleep(0.5)
        ctl = s.get("ctl-r1")
        t_kill = time.monotonic()
        ctl.proc.send_signal(signal.SIGKILL)
        lost = ev.wait_for(lambda m: m.kind == "controller_lost", 5)
        assert lost, "the supervisor saw the token go"
        assert lost[0] - t_kill < 0.1, f"seen after {1e3 * (lost[0] - t_kill):.0f} ms"
        ctl.proc.wait(5)
        stood, back = count(ev, "stood"), count(ev, "controller_back")
        ctl.start()  # a new controller process
        assert wait_count(ev, "controller_back", back + 1, 15), "the new controller's token is seen"
        assert wait_count(ev, "stood", stood + 1, 40), [m.kind for _, m in ev.items]


def _garbage(kind: str) -> list[bytes]:
    """Bad payloads: not msgpack, a list, wrong version, right envelope with bad fields."""
    bad = [b"\xc1\x00 not msgpack", msgpack.packb([1, 2, 3]), msgpack.packb({"v": 99, "msg": kind})]
    bad.append(msgpack.packb({"v": 1, "msg": kind, "frame": "x", "q": [float("nan")] * 25, "state": 7,
                              "kind": "nope", "robots": [1], "angles": [1e9] * 25}))
    return bad


def test_malformed_messages_on_every_topic_are_dropped_and_counted(tmp_path):
    services = one_robot("back", 5) + [("monitor", MON, ["--every", "30"])]
    topics = {K.sensors("r1"): "sensor_frame", K.joint_request("r1"): "joint_request",
              K.status("r1"): "getup_status", K.truth("r1"): "ground_truth",
              K.events("r1"): "supervisor_event", K.referee(): "referee_state", K.sim_cmd("r1"): "sim_cmd"}
    with system(tmp_path, services) as (s, session):
        ev = events(session)
        start_all(s)
        assert ev.wait_for(lambda m: m.kind == "fall", 30)
        time.sleep(1.0)
        for key, kind in topics.items():
            for p in _garbage(kind):
                session.put(key, p)
        time.sleep(1.0)
        sim = stats(session, K.stats("sim"))["drops"]["dropped_by_key"]
        ctl = stats(session, K.stats("controller", "r1"))["dropped_by_key"]
        sup = stats(session, K.stats("supervisor"))["dropped_by_key"]
        mon = stats(session, K.stats("monitor"))["dropped_by_key"]
        assert sim.get(K.joint_request("r1")) == 4 and sim.get(K.sim_cmd("r1")) == 4
        assert ctl.get(K.sensors("r1")) == 4
        for key in (K.sensors("r1"), K.status("r1"), K.truth("r1")):
            assert sup.get(key) == 4, (key, sup)
        for key in (K.sensors("r1"), K.joint_request("r1"), K.status("r1"), K.truth("r1"), K.events("r1"), K.referee()):
            assert mon.get(key) == 4, (key, mon)
        assert ev.wait_for(lambda m: m.kind == "stood", 30), "the services kept running: the robot stood"
        for svc in s.services:
            assert svc.proc.poll() is None, f"{svc.name} died"


def test_access_control_denies_an_unauthorised_joint_request_publisher(tmp_path):
    from services import up
    from services.bus import session as zs

    port = up.free_port()
    ep = f"tcp/127.0.0.1:{port}"
    root = os.path.dirname(os.path.dirname(__file__))
    router = subprocess.Popen([sys.executable, "-m", "services.bus.router", "--zenoh",
                               os.path.join(root, "deploy", "acl", "router-acl.json5"), "--listen", ep])
    opened = []

    def client(user, pw):
        c = zs.open_session(zs.config(mode="client", connect=[ep], listen=[], user=user, password=pw))
        opened.append(c)
        return c

    try:
        viewer = client("monitor", "mon-secret")
        got = []
        viewer.declare_subscriber("nao/**", lambda smp: got.append((str(smp.key_expr), smp.payload.to_bytes())))
        ctl1, ctl2, intruder = client("ctl-r1", "r1-secret"), client("ctl-r2", "r2-secret"), client("intruder", "intruder-secret")
        time.sleep(0.5)
        for i in range(5):
            ctl1.put("nao/r1/joint_request", b"ctl-r1 %d" % i)
            intruder.put("nao/r1/joint_request", b"intruder %d" % i)
            ctl2.put("nao/r1/joint_request", b"ctl-r2 %d" % i)  # another robot's controller
            ctl2.put("nao/r2/joint_request", b"ctl-r2 own %d" % i)
            intruder.put("nao/r1/sensors", b"sensors %d" % i)  # other keys stay open
        time.sleep(0.7)
        joints = [p for k, p in got if k == "nao/r1/joint_request"]
        assert joints == [b"ctl-r1 %d" % i for i in range(5)]
        assert [p for k, p in got if k == "nao/r2/joint_request"] == [b"ctl-r2 own %d" % i for i in range(5)]
        assert len([1 for k, _ in got if k == "nao/r1/sensors"]) == 5
        with pytest.raises(RuntimeError, match="cannot open"):  # a wrong password is refused at the handshake
            zs.open_session(zs.config(mode="client", connect=[ep], listen=[], user="ctl-r1", password="guess"), attempts=1)
    finally:
        for c in opened:
            c.close()
        router.terminate()
        router.wait(10)


def test_controller_service_never_imports_pybullet(tmp_path):
    code = r"""
import sys, numpy as np
from services.bus import session as zs, wire
from services.controller_service import ControllerService
from tests.helpers import frame
s = zs.open_session(zs.config(connect=[], listen=["tcp/127.0.0.1:0"]))
svc = ControllerService(s, "r1")
svc.start()
class Sample:
    def __init__(self, p): self.payload = type("P", (), {"to_bytes": lambda _s: p})()
for k in range(1, 30):
    svc._on_frame(Sample(wire.encode("sensor_frame", frame(90.0, n=k, t=k * 0.01))))
svc.close(); s.close()
print("frames", svc.frames, "pybullet", "pybullet" in sys.modules)
"""
    root = os.path.dirname(os.path.dirname(__file__))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "frames 29 pybullet False" in out.stdout, out.stdout


def test_controller_hot_reload_keeps_the_good_set_and_takes_a_good_edit(tmp_path):
    """A bad motion file never replaces the running set; a good edit is taken."""
    import shutil

    from services.bus import session as zs
    from services.controller_service import ControllerService
    from services.motion_loader import MOTIONS_DIR

    d = tmp_path / "motions"
    shutil.copytree(MOTIONS_DIR, d)
    s = zs.open_session(zs.config(connect=[], listen=["tcp/127.0.0.1:0"]))
    svc = ControllerService(s, "r1", motions_dir=d, reload_s=0.1)
    svc.start()
    try:
        before = svc.engine.motions
        (d / "back.yaml").write_text("name: back\nkeyframes: [ {garbage")
        deadline = time.monotonic() + 5
        while svc.library.rejected == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert svc.library.rejected == 1 and svc.engine.motions is before
        assert "back.yaml" in svc.stats()["last_reload_error"]
        shutil.copy(MOTIONS_DIR / "back.yaml", d / "back.yaml")
        deadline = time.monotonic() + 5
        while svc.reloads == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert svc.reloads == 1 and svc.engine.motions is not before
    finally:
        svc.close()
        s.close()


def test_a_killed_router_is_restarted_and_the_loop_goes_on_through_it(tmp_path):
    """The router only introduces the peers: while it is down the simulator and the controller keep
    their direct link, and once `up` has restarted it the services are found through it again."""
    from services.bus import session as zs

    with system(tmp_path, [("sim", SIM, ["--robots", "1", "--scenario", "back", "--seed", "1"]),
                           ("ctl-r1", CTL, ["--robot", "r1"])]) as (s, session):
        start_all(s)
        reqs = Collector(session, K.joint_request("r1"), "joint_request")
        assert reqs.wait_for(lambda m: m.frame > 50, 40), "the loop runs"
        router = s.get("router")
        router.proc.send_signal(signal.SIGKILL)
        router.proc.wait(5)
        time.sleep(0.5)
        n = len(reqs.items)
        time.sleep(1.0)
        assert len(reqs.items) > n + 50, "requests still flow with the router down (100 per second)"
        assert s.watch() == ["router"] and router.restarts == 1
        time.sleep(1.5)  # the services' reconnect period is 0.1-0.5 s
        late = zs.open_session(zs.config(connect=[s.endpoint]))  # knows only the router
        try:
            fresh = Collector(late, K.joint_request("r1"), "joint_request")
            assert fresh.wait_for(lambda m: True, 15), "a newcomer finds the loop through the new router"
        finally:
            late.close()


def test_up_restarts_a_crashed_service(tmp_path):
    with system(tmp_path, [("ctl-r1", CTL, ["--robot", "r1"])]) as (s, session):
        start_all(s)
        ctl = s.get("ctl-r1")
        time.sleep(2.0)
        ctl.proc.send_signal(signal.SIGKILL)
        ctl.proc.wait(5)
        assert s.watch() == ["ctl-r1"] and ctl.restarts == 1
        assert ctl.proc.poll() is None, "running again"


def test_up_does_not_restart_a_service_that_refused_its_arguments(tmp_path):
    """Exit code 2 is bad input (here an endpoint Zenoh rejects): a restart would fail the same way."""
    with system(tmp_path, [("ctl-r1", CTL, ["--robot", "r1", "--listen", "nowhere"])]) as (s, session):
        start_all(s)
        ctl = s.get("ctl-r1")
        assert ctl.proc.wait(30) == 2
        assert s.watch() == [] and ctl.restarts == 0 and s.refused == ["ctl-r1"] and ctl.refused
        assert s.watch() == [] and s.refused == ["ctl-r1"], "named once"


def test_up_stops_cleanly_on_ctrl_c_and_writes_its_summary(tmp_path):
    out = tmp_path / "up"
    summary = tmp_path / "s.json"
    p = subprocess.Popen([sys.executable, "-m", "services.cli", "up", "--robots", "1", "--scenario", "back",
                          "--duration", "300", "--no-monitor", "--out", str(out), "--json", str(summary)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    time.sleep(12.0)
    p.send_signal(signal.SIGINT)
    text, _ = p.communicate(timeout=60)
    assert p.returncode == 0, text
    data = __import__("json").loads(summary.read_text())
    r1 = data["robots"]["r1"]
    assert r1["falls"] >= 1 and data["loop"]["frames"] > 100
    assert 0 <= r1["attempts_stood"] <= r1["attempts_finished"] <= r1["attempts"], "attempts reported per attempt"
    assert data["seconds"] < 60, "stopped on Ctrl-C, not at --duration"
    left = subprocess.run(["pgrep", "-f", str(out)], capture_output=True, text=True).stdout.split()
    assert not left, f"processes left: {left}"


def test_controller_holds_a_safe_request_when_frames_stop(tmp_path):
    """After 100 ms without frames: its last request, stiffness capped at the stand's, frame -1,
    status 'hold', inside the joint limits; every answer before echoed its frame."""
    from services import up
    from services.bus import session as zs
    from services.controller_service import ControllerService
    from tests.helpers import frame

    ep = f"tcp/127.0.0.1:{up.free_port()}"
    s = zs.open_session(zs.config(connect=[], listen=[ep]))
    watcher = zs.open_session(zs.config(connect=[ep]))
    reqs = Collector(watcher, K.joint_request("r1"), "joint_request")
    stats_ = Collector(watcher, K.status("r1"), "getup_status")
    svc = ControllerService(s, "r1")
    svc.start()
    time.sleep(0.5)

    try:
        for k in range(1, 60):
            svc._on_frame(Sample(wire.encode("sensor_frame", frame(90.0, n=k, t=k * 0.01))))
            time.sleep(0.002)
        assert reqs.wait_for(lambda m: m.frame == 59, 5)
        hold = reqs.wait_for(lambda m: m.frame == -1, 2)
        assert hold, "a hold within 2 s of the last frame"
        assert hold[0] - max(t for t, m in reqs.items if m.frame == 59) >= 0.09
        last = next(m for _, m in reqs.items if m.frame == 59)
        h = hold[1]
        assert np.allclose(h.angles, last.angles)
        assert np.all(h.stiffness <= np.minimum(last.stiffness, svc.engine.stand_stiffness) + 1e-12)
        lim = svc.engine.limits
        assert lim.violations(h.angles) == 0
        assert stats_.wait_for(lambda m: m.state == "hold", 2)
        assert [m.frame for _, m in reqs.items if m.frame >= 0] == list(range(1, 60))
    finally:
        svc.close()
        watcher.close()
        s.close()
