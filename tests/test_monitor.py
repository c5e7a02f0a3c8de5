"""The monitor: live topics over the Foxglove SDK's WebSocket server (checked with a WebSocket
client), an MCAP recording that carries every topic with its JSON Schema, figure 6.1 from it, and
the terminal table."""
from __future__ import annotations

import asyncio
import json
import struct
import threading
import time

import pytest

from getup_core.messages import JointRequest, Status
from services.bus import session as zs
from services.bus import wire
from services.bus.keys import Keys
from services.monitor_service import MonitorService
from services.up import free_port

K = Keys()


@pytest.fixture
def bus():
    port = free_port()
    ep = f"tcp/127.0.0.1:{port}"
    mon = zs.open_session(zs.config(connect=[], listen=[ep]))
    pub = zs.open_session(zs.config(connect=[ep], listen=["tcp/127.0.0.1:0"]))
    yield mon, pub
    pub.close()
    mon.close()


def _publish(session, stop: threading.Event) -> None:
    p = session.declare_publisher(K.status("r1"))
    k = 0
    while not stop.is_set():
        k += 1
        p.put(wire.encode("getup_status", Status(state="getting_up", motion="back", keyframe=2, keyframe_name="Sit_2",
                                                 attempt=1, frame=k, time=k * 0.01)), attachment=wire.attachment(k))
        time.sleep(0.01)


async def _watch(port: int, topic: str, n: int) -> tuple[dict, list[dict]]:
    import websockets

    async with websockets.connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"]) as ws:
        channel = None
        got = []
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and len(got) < n:
            msg = await asyncio.wait_for(ws.recv(), timeout=5)
            if isinstance(msg, str):
                d = json.loads(msg)
                if d.get("op") == "advertise" and channel is None:
                    for ch in d["channels"]:
                        if ch["topic"] == topic:
                            channel = ch
                            await ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": ch["id"]}]}))
            elif msg[0] == 1:  # message data: opcode, subscription id u32, log time u64, payload
                sub, _t = struct.unpack_from("<IQ", msg, 1)
                assert sub == 1
                got.append(json.loads(msg[13:]))
        return channel, got


def test_foxglove_websocket_serves_live_topics_and_mcap_records_them(bus, tmp_path):
    from mcap.reader import make_reader

    mon_session, pub_session = bus
    rec = tmp_path / "r.mcap"
    mon = MonitorService(mon_session, K, record=str(rec), foxglove_port=0)
    mon.start()
    stop = threading.Event()
    t = threading.Thread(target=_publish, args=(pub_session, stop))
    t.start()
    try:
        channel, got = asyncio.run(_watch(mon.port, "/" + K.status("r1"), 20))
    finally:
        stop.set()
        t.join()
        time.sleep(0.2)
        table = mon.table()
        mon.close()
    assert channel is not None and channel["encoding"] == "json" and channel["schemaEncoding"] == "jsonschema"
    assert json.loads(channel["schema"])["title"] == "nao.GetUpStatus"
    assert len(got) >= 20 and got[0]["state"] == "getting_up" and got[0]["keyframe_name"] == "Sit_2"
    frames = [g["frame"] for g in got]
    assert frames == sorted(frames), "in order"
    with open(rec, "rb") as f:
        reader = make_reader(f)
        msgs = [(c.topic, s.name, json.loads(m.data)) for s, c, m in reader.iter_messages()]
    assert len(msgs) >= len(got) and {(t, n) for t, n, _ in msgs} == {("/nao/r1/getup/status", "nao.GetUpStatus")}
    assert "r1" in table and "getting_up" in table and "Sit_2" in table


def test_plot_from_a_recording_and_its_errors(tmp_path):
    """Figure 6.1 from a recording written by the monitor from a real (in-process) get-up."""
    from services import recording
    from services.engine_setup import load_engine
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    import foxglove

    from services.bus.schemas import SCHEMAS

    path = tmp_path / "g.mcap"
    ctx = foxglove.Context()
    writer = foxglove.open_mcap(str(path), allow_overwrite=True, context=ctx)
    chans = {k: foxglove.Channel("/nao/r1/" + topic, message_encoding="json", context=ctx,
                                 schema=foxglove.Schema(name=SCHEMAS[k]["title"], encoding="jsonschema",
                                                        data=json.dumps(SCHEMAS[k]).encode()))
             for topic, k in (("sensors", "sensor_frame"), ("truth", "ground_truth"), ("getup/status", "getup_status"),
                              ("joint_request", "joint_request"))}
    from services.monitor_service import _json

    robot = SimRobot()
    frame = robot.reset(TrialSpec(scenario="back", seed=1))
    engine = load_engine()
    for _ in range(500):
        chans["sensor_frame"].log(_json(frame.to_dict()))
        gt = robot.truth()
        chans["ground_truth"].log(_json(gt.to_dict()))
        req, st = engine.step(frame)
        chans["joint_request"].log(_json(req.to_dict()))
        chans["getup_status"].log(_json(st.to_dict()))
        frame = robot.step(req)
    robot.close()
    writer.close()
    png, r, ep = recording.plot(path, tmp_path / "f.png")
    assert png.exists() and png.stat().st_size > 20_000 and r == "r1" and ep == 0
    with pytest.raises(ValueError, match="--robot 'r9'"):
        recording.plot(path, tmp_path / "x.png", robot="r9")
    with pytest.raises(ValueError, match="not an MCAP"):
        bad = tmp_path / "bad.mcap"
        bad.write_bytes(b"nope")
        recording.plot(bad, tmp_path / "x.png")


def test_recorded_json_is_valid_with_and_without_non_finite_values():
    import json as _j

    from services.monitor_service import _json

    assert _j.loads(_json({"a": [1.0, 2.5], "b": "x"})) == {"a": [1.0, 2.5], "b": "x"}
    out = _json({"a": [1.0, float("nan")], "b": {"c": float("inf")}})
    assert b"NaN" not in out and b"Infinity" not in out  # strict JSON: Foxglove would reject these
    assert _j.loads(out) == {"a": [1.0, None], "b": {"c": None}}


def test_outputs_that_cannot_open_are_one_line_errors_before_anything_is_subscribed(bus, tmp_path):
    """A recording in a folder not yet made is made; one that cannot be written, or a Foxglove
    port already taken, is a ValueError naming the option (the CLI prints it and exits 2)."""
    mon, _ = bus
    nested = tmp_path / "a" / "b" / "game.mcap"
    svc = MonitorService(mon, K, str(nested), None)
    svc.open_outputs()
    svc.close()
    assert nested.exists()
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(ValueError, match=r"^--record .*: cannot write"):
        MonitorService(mon, K, str(blocker / "x.mcap"), None).open_outputs()
    first = MonitorService(mon, K, None, 0)
    first.open_outputs()
    try:
        second = MonitorService(mon, K, None, first.server.port)
        with pytest.raises(ValueError, match=rf"^--foxglove-port {first.server.port}: .*in use"):
            second.open_outputs()
        assert second._decl == [], "nothing subscribed"
    finally:
        first.close()


def test_the_recording_holds_each_robots_3d_scene_and_the_plot_reader_skips_it(bus, tmp_path):
    """Sensor frames and truth of a real (in-process) robot over the bus, in either order: the
    monitor records a foxglove.SceneUpdate every 4th frame, placed from that frame's joint angles, and
    `recording.read` still reads the robot's JSON topics beside it."""
    from mcap.reader import make_reader

    from services import recording
    from services.robot import SimRobot
    from services.scene import RobotScene
    from services.sim.factory import TrialSpec

    mon_session, pub_session = bus
    rec = tmp_path / "s.mcap"
    mon = MonitorService(mon_session, K, record=str(rec))
    mon.start()
    sensors, truth = pub_session.declare_publisher(K.sensors("r1")), pub_session.declare_publisher(K.truth("r1"))
    robot = SimRobot()
    frame = robot.reset(TrialSpec(scenario="back", seed=1))
    hold = JointRequest(robot.start.pose, robot.scenario.hold)
    sent = []
    try:
        time.sleep(0.5)
        for k in range(40):
            gt = robot.truth()
            first, second = ((sensors, "sensor_frame", frame), (truth, "ground_truth", gt))[::1 if k % 8 < 4 else -1]
            first[0].put(wire.encode(first[1], first[2]), attachment=wire.attachment(k))
            time.sleep(0.005)  # the two keys in either order: a scene pairs the same frame's halves
            second[0].put(wire.encode(second[1], second[2]), attachment=wire.attachment(k))
            sent.append((frame, gt))
            time.sleep(0.01)
            frame = robot.step(hold)
        time.sleep(0.5)
    finally:
        robot.close()
        mon.close()
    with open(rec, "rb") as f:
        scenes = [(c.message_encoding, s.name) for s, c, m in make_reader(f).iter_messages() if c.topic == "/nao/r1/scene"]
    with_truth = [gt.frame for _, gt in sent if gt.frame % 4 == 0]
    assert scenes and set(scenes) == {("protobuf", "foxglove.SceneUpdate")}
    assert len(with_truth) - 2 <= len(scenes) <= len(with_truth), "one scene per 4th truth frame"
    lives = recording.read(rec, "r1")
    assert sum(len(life) for life in lives) >= 30 and all("scene" not in v for life in lives for v in life.values())
    assert len(RobotScene().primitives(sent[-1][0].q, sent[-1][1].torso_position, sent[-1][1].torso_quaternion)) >= 15
