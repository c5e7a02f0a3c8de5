"""The monitor: a remote client that watches every robot.

- A live table in the terminal, one row per robot: the controller's state, motion, keyframe and
  attempt, the time since its last fall, its penalties, and the loop latency (from the sensor
  frame's send time to the send time of the request that answers it, both from the attachments;
  the same clock on one host, so across hosts read it as indicative only).
- The live topics served to Foxglove through the Foxglove SDK's WebSocket server
  (`--foxglove-port`; subprotocol foxglove.sdk.v1): open Foxglove, connect to
  ws://<monitor host>:<port>, and every topic appears as /nao/<robot>/<topic> with its schema.
- Every topic recorded to an MCAP file (`--record FILE`), JSON-encoded with its JSON Schema, which
  Foxglove opens and `nao-getup plot RECORDING` turns into figure 6.1.
- Each robot as a 3D scene, live and in the recording: `/nao/<robot>/scene` (foxglove.SceneUpdate,
  25 Hz; services/scene.py) holds the robot's collision primitives placed from the measured joint
  angles on the true torso pose, so Foxglove's 3D panel shows the get-up as the simulator steps it.

Every message is checked on decode like everywhere else; a bad one is dropped and counted.
"""
from __future__ import annotations

import argparse
import json
import logging
import sys
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import orjson

from .bus import session as zs
from .bus import wire
from .bus.keys import Keys
from .bus.schemas import SCHEMAS, TOPIC_KIND

log = logging.getLogger("nao.monitor")


def _json(d: dict) -> bytes:
    """A message as strict JSON for the recording and Foxglove (which rejects NaN): orjson writes a
    non-finite float as null, and every finite float in its shortest exact form, as `json` does,
    at a twentieth of the cost (about 3 against 60 us a message; the monitor writes 800 a second
    for two robots)."""
    return orjson.dumps(d)


@dataclass
class _Row:
    state: str = "-"
    motion: str | None = None
    keyframe: str | None = None
    attempt: int = 0
    time: float = 0.0
    last_fall: float | None = None  # monotonic time the last fall event arrived
    penalties: int = 0
    referee: str = "-"
    frame_sent: dict = field(default_factory=dict)  # frame -> send ns
    latency_ms: deque = field(default_factory=lambda: deque(maxlen=200))
    scene: object = None  # FramePairs: a frame's joint angles with the same frame's torso pose


SCENE_EVERY = 4  # frames: the 3D scene at 25 Hz, smooth to the eye at a quarter of the cost


class MonitorService:
    def __init__(self, session, keys: Keys = Keys(), record: str | None = None, foxglove_port: int | None = None,
                 foxglove_host: str = "127.0.0.1") -> None:
        self.session = session
        self.keys = keys
        self.rows: dict[str, _Row] = {}
        self.lock = threading.Lock()
        self.drops = wire.Drops("monitor")
        self.stop = threading.Event()
        self.messages = 0
        self.record_path = record
        self.foxglove_port = foxglove_port
        self.foxglove_host = foxglove_host
        self.server = None
        self.writer = None
        self.channels: dict[str, object] = {}
        self._scene = None
        self._decl = []

    def open_outputs(self) -> None:
        """The recording and the Foxglove server; ValueError naming the option when either cannot
        be opened (a folder that cannot be made, a port in use), before anything is subscribed."""
        if self.writer is not None or self.server is not None or not (self.record_path or self.foxglove_port is not None):
            return
        import foxglove

        foxglove.set_log_level("ERROR")
        if self.record_path:
            try:
                Path(self.record_path).parent.mkdir(parents=True, exist_ok=True)
                self.writer = foxglove.open_mcap(self.record_path, allow_overwrite=True)
            except (OSError, RuntimeError) as e:
                raise ValueError(f"--record {self.record_path}: cannot write: {e}") from None
        if self.foxglove_port is not None:
            try:
                self.server = foxglove.start_server(name="nao-getup", host=self.foxglove_host, port=self.foxglove_port)
            except (OSError, RuntimeError) as e:
                raise ValueError(f"--foxglove-port {self.foxglove_port}: {str(e).removeprefix('FoxgloveError: ')}") from None
            log.info("Foxglove WebSocket on ws://%s:%d", self.foxglove_host, self.server.port)

    def start(self) -> None:
        self.open_outputs()
        self._decl.append(self.session.declare_subscriber(self.keys.everything(), self._on_sample))
        self._decl.append(self.session.declare_queryable(self.keys.stats("monitor"), self._on_stats))

    @property
    def port(self) -> int | None:
        return None if self.server is None else self.server.port

    def close(self) -> None:
        self.stop.set()
        for d in self._decl:
            try:
                d.undeclare()
            except Exception:
                pass
        if self.writer is not None:
            self.writer.close()
        if self.server is not None:
            self.server.stop()

    def _channel(self, key: str, kind: str):
        ch = self.channels.get(key)
        if ch is None:
            import foxglove

            schema = SCHEMAS[kind]
            ch = foxglove.Channel("/" + key, message_encoding="json",
                                  schema=foxglove.Schema(name=schema["title"], encoding="jsonschema",
                                                         data=json.dumps(schema).encode()))
            self.channels[key] = ch
        return ch

    def _on_stats(self, query) -> None:
        query.reply(self.keys.stats("monitor"), json.dumps({"messages": self.messages, **self.drops.to_dict()}).encode())

    def _on_sample(self, sample) -> None:
        key = str(sample.key_expr)
        robot, topic = self.keys.split(key)
        kind = TOPIC_KIND.get(topic)
        if kind is None:
            return  # commands, queries' replies, stats: not recorded
        msg = self.drops.decode(kind, sample)
        if msg is None:
            return
        att = wire.read_attachment(sample.attachment)
        d = msg.to_dict()
        self.messages += 1
        with self.lock:
            self._update(robot, topic, msg, att)
        if self.writer is not None or self.server is not None:
            now = time.time_ns()
            self._channel(key, kind).log(_json(d), log_time=now)
            if topic in ("truth", "sensors") and robot is not None:
                with self.lock:
                    pair = self._scene_pair(robot, topic, msg)
                if pair is not None:
                    self._log_scene(key, robot, *pair, now)

    def _scene_pair(self, robot: str, topic: str, msg):
        """(q, truth) of one frame once both halves arrived, every SCENE_EVERY-th frame."""
        row = self.rows.setdefault(robot, _Row())
        if row.scene is None:
            from .scene import FramePairs  # the scene's figures load only where a scene is served

            row.scene = FramePairs(every=SCENE_EVERY)
        return row.scene.add_q(msg.frame, msg.q) if topic == "sensors" else row.scene.add_truth(msg.frame, msg)

    def _log_scene(self, robot_key: str, robot: str, q, gt, now: int) -> None:
        """The robot's 3D scene: a frame's measured joint angles on the same frame's torso pose."""
        from foxglove.channels import SceneUpdateChannel

        from .scene import RobotScene, scene_update

        if self._scene is None:
            self._scene = RobotScene()
        key = robot_key.rsplit("/", 1)[0] + "/scene"
        ch = self.channels.get(key)
        if ch is None:
            ch = self.channels[key] = SceneUpdateChannel("/" + key)
        prims = self._scene.primitives(q, gt.torso_position, gt.torso_quaternion)
        ch.log(scene_update(robot, prims, now), log_time=now)

    def _update(self, robot, topic, msg, att) -> None:
        if topic == "referee/state":
            for name, r in msg.robots.items():
                row = self.rows.setdefault(name, _Row())
                row.penalties = r.penalties
                row.referee = r.state
            return
        if robot is None:
            return
        row = self.rows.setdefault(robot, _Row())
        if topic == "sensors" and att is not None:
            row.frame_sent[msg.frame] = att[1]
            row.frame_sent.pop(msg.frame - 100, None)
            row.time = msg.time
        elif topic == "joint_request" and att is not None and msg.frame >= 0:
            sent = row.frame_sent.get(msg.frame)
            if sent is not None:
                row.latency_ms.append((att[1] - sent) / 1e6)
        elif topic == "getup/status":
            row.state, row.motion, row.attempt = msg.state, msg.motion, msg.attempt
            row.keyframe = msg.keyframe_name
        elif topic == "supervisor/events" and msg.kind == "fall":
            row.last_fall = time.monotonic()  # the monitor's clock: robot clocks restart when a robot is reset

    def table(self) -> str:
        lines = [f"{'robot':6s} {'state':11s} {'motion':18s} {'keyframe':22s} {'att':>3s} {'since fall':>10s} "
                 f"{'referee':10s} {'pen':>3s} {'latency p50/max':>16s}"]
        with self.lock:
            for name, r in sorted(self.rows.items()):
                lat = sorted(r.latency_ms)
                lat_s = f"{lat[len(lat) // 2]:.2f}/{lat[-1]:.2f} ms" if lat else "-"
                since = f"{time.monotonic() - r.last_fall:.1f} s" if r.last_fall is not None else "-"
                lines.append(f"{name:6s} {r.state:11s} {(r.motion or '-')[:18]:18s} {(r.keyframe or '-')[:22]:22s} "
                             f"{r.attempt:3d} {since:>10s} {r.referee:10s} {r.penalties:3d} {lat_s:>16s}")
        return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="nao-getup monitor", description=__doc__.split("\n")[0])
    zs.add_arguments(ap)
    ap.add_argument("--record", metavar="FILE.mcap", help="record every topic to this MCAP file")
    ap.add_argument("--foxglove-port", type=int, help="serve the live topics to Foxglove on this port (0: any)")
    ap.add_argument("--foxglove-host", default="127.0.0.1", help="address to serve on (0.0.0.0: other machines)")
    ap.add_argument("--every", type=float, default=1.0, help="table period [s]")
    ap.add_argument("--duration", type=float, help="stop after this many seconds")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s")
    try:
        session = zs.from_args(args)
    except (ValueError, RuntimeError) as e:
        print(f"monitor: {e}", file=sys.stderr)
        return 2
    svc = MonitorService(session, Keys(args.prefix), args.record, args.foxglove_port, args.foxglove_host)
    try:
        svc.open_outputs()
    except ValueError as e:
        svc.close()
        session.close()
        print(f"monitor: {e}", file=sys.stderr)
        return 2
    tty = sys.stdout.isatty()

    def tick() -> None:
        print(("\x1b[2J\x1b[H" if tty else "") + svc.table() + ("" if tty else "\n"), flush=True)

    return zs.serve(svc, session, every=args.every, tick=tick, duration=args.duration)


if __name__ == "__main__":
    sys.exit(main())
