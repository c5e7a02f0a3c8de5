"""The controller service: getup_core's engine wrapped for one robot on the bus.

It subscribes `nao/<robot>/sensors`, runs `GetUpEngine.step` on every frame and publishes the
joint request (echoing the frame number, (seq, send time) in the attachment) and the status.
It never subscribes to the truth and never imports pybullet (tested in a subprocess).

- **Bad frames** (not msgpack, wrong schema, wrong lengths, non-finite or out-of-range values)
  are dropped and counted; the engine's own plausibility check counts what passes the wire but
  no NAO could report.
- **A new life**: a frame number below the last one means the robot was reset (a new trial, or
  put back after a penalty); the engine is reset (`GetUpEngine.reset`).
- **Safe hold**: when frames stop for `hold_after_s`, it publishes, every 100 ms, its last request
  with the stiffness capped at the stand's (frame -1, state `hold`), so a robot whose sensor
  stream broke keeps its pose without pushing harder. Every request is clipped to the joint
  limits by the engine; the hold reuses one, so it never leaves them either.
- **Hot reload**: the motion directory is polled every `reload_s`; a changed set is loaded and
  validated in full and swapped in only if good, else one line is logged, the error counted,
  and the running set kept (MotionLibrary).
- Liveliness token `nao/<robot>/alive/controller`; `stats/controller/<robot>` answers counters.
"""
from __future__ import annotations

import argparse
import gc
import json
import logging
import sys
import threading
import time
from pathlib import Path

import numpy as np

from getup_core.messages import JointRequest, Status

from .bus import session as zs
from .bus import wire
from .bus.keys import Keys, check_robot

log = logging.getLogger("nao.controller")


def _mtimes(directory: Path) -> tuple:
    return tuple(sorted((p.name, p.stat().st_mtime_ns, p.stat().st_size) for p in directory.glob("*.yaml")))


class ControllerService:
    def __init__(self, session, robot: str, keys: Keys = Keys(), motions_dir: str | Path | None = None,
                 ablate: tuple[str, ...] = (), hold_after_s: float = 0.1, reload_s: float = 0.5) -> None:
        from . import motion_loader
        from .engine_setup import EngineOptions, load_engine

        self.session = session
        self.robot = check_robot(robot)
        self.keys = keys
        self.ablate = EngineOptions(ablate=ablate).ablate  # checked
        self.library = motion_loader.MotionLibrary(motions_dir or motion_loader.MOTIONS_DIR)
        self.engine = load_engine(EngineOptions(ablate=self.ablate), motions=self.library.motions)
        self.lock = threading.Lock()
        self.drops = wire.Drops(f"controller {robot}")
        self.stop = threading.Event()
        self.hold_after_s = hold_after_s
        self.reload_s = reload_s
        self.last_frame_t = None
        self.last_frame_no = None
        self.seq = 0
        self.frames = 0
        self.holds = 0
        self.resets = 0
        self.reloads = 0
        self.step_ms: list[float] = []
        self._decl = []

    # ------------------------------------------------------------------ bus
    def start(self) -> None:
        s = self.session
        self.pub_req = zs.loop_publisher(s, self.keys.joint_request(self.robot))
        self.pub_status = s.declare_publisher(self.keys.status(self.robot))
        self._decl.append(s.declare_subscriber(self.keys.sensors(self.robot), zs.direct(self._on_frame)))
        self._decl.append(s.declare_queryable(self.keys.stats("controller", self.robot), self._on_stats))
        self._decl.append(s.liveliness().declare_token(self.keys.alive(self.robot, "controller")))
        self._signature = _mtimes(self.library.directory)  # before the thread starts: an edit from now on is seen
        self._threads = [threading.Thread(target=self._watch, daemon=True, name="controller-watch")]
        for t in self._threads:
            t.start()

    def close(self) -> None:
        self.stop.set()
        for t in getattr(self, "_threads", []):
            t.join(timeout=2.0)
        for d in self._decl:
            try:
                d.undeclare()
            except Exception:
                pass

    def _on_frame(self, sample) -> None:
        frame = self.drops.decode("sensor_frame", sample)
        if frame is None:
            return
        t0 = time.perf_counter()
        with self.lock:
            if self.last_frame_no is not None and frame.frame < self.last_frame_no - 1:
                self.engine.reset()  # the robot was reset: a new life
                self.resets += 1
            self.last_frame_no = frame.frame
            req, status = self.engine.step(frame)
            self.last_frame_t = time.monotonic()
            self.frames += 1
            self.seq += 1
            seq = self.seq
        self.pub_req.put(wire.encode("joint_request", req), attachment=wire.attachment(seq))
        self.step_ms.append((time.perf_counter() - t0) * 1e3)
        if len(self.step_ms) > 100_000:
            del self.step_ms[:50_000]
        self.pub_status.put(wire.encode("getup_status", status), attachment=wire.attachment(seq))

    def _on_stats(self, query) -> None:
        query.reply(self.keys.stats("controller", self.robot), json.dumps(self.stats()).encode())

    def stats(self) -> dict:
        a = np.asarray(self.step_ms) if self.step_ms else np.zeros(1)
        return {"robot": self.robot, "frames": self.frames, "holds": self.holds, "resets": self.resets,
                "reloads": self.reloads, "reload_errors": self.library.rejected,
                "last_reload_error": self.library.last_error, "frame_errors": self.engine.status.frame_errors,
                "step_ms": {"p50": round(float(np.percentile(a, 50)), 3), "p99": round(float(np.percentile(a, 99)), 3)},
                **self.drops.to_dict()}

    # ------------------------------------------------------------------ watchdog: safe hold, reload
    def _watch(self) -> None:
        sig = self._signature
        next_reload = time.monotonic() + self.reload_s
        while not self.stop.wait(0.1):
            now = time.monotonic()
            if self.last_frame_t is not None and now - self.last_frame_t > self.hold_after_s:
                self._hold()
            if now >= next_reload:
                next_reload = now + self.reload_s
                new = _mtimes(self.library.directory)
                if new != sig:
                    sig = new
                    self._reload()

    def _hold(self) -> None:
        with self.lock:
            last = self.engine.last
            if last is None:
                return
            stiffness = np.minimum(last.stiffness, self.engine.stand_stiffness)
            req = JointRequest(self.engine.limits.clip(last.angles), stiffness, -1)
            st = Status(state="hold", attempt=self.engine.status.attempt, frame=-1, time=self.engine.time)
            self.holds += 1
            self.seq += 1
            seq = self.seq
        self.pub_req.put(wire.encode("joint_request", req), attachment=wire.attachment(seq))
        self.pub_status.put(wire.encode("getup_status", st), attachment=wire.attachment(seq))

    def _reload(self) -> bool:
        from .engine_setup import ablated

        ok = self.library.reload()
        if not ok:
            log.error("controller %s: motion reload rejected, keeping the running set: %s", self.robot,
                      self.library.last_error)
            return False
        with self.lock:
            self.engine.set_motions(ablated(self.library.motions, self.ablate))
        self.reloads += 1
        log.info("controller %s: motions reloaded (%d)", self.robot, len(self.library.motions))
        return True


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="nao-getup controller", description=__doc__.split("\n")[0])
    zs.add_arguments(ap)
    ap.add_argument("--robot", default="r1")
    ap.add_argument("--motions", help="motion directory (default: the package's motions/)")
    ap.add_argument("--ablate", default="", help="comma list of balancer, compensation, conditions")
    ap.add_argument("--stats", metavar="FILE", help="write the counters here at exit")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(name)s: %(message)s")
    from getup_core.keyframes import MotionError

    try:
        check_robot(args.robot)
        ablate = tuple(a for a in args.ablate.split(",") if a)
        session = zs.from_args(args)
    except (ValueError, RuntimeError) as e:
        print(f"controller: {e}", file=sys.stderr)
        return 2
    try:
        svc = ControllerService(session, args.robot, Keys(args.prefix), args.motions, ablate)
    except (ValueError, MotionError) as e:
        session.close()
        print(f"controller: {e}", file=sys.stderr)
        return 2
    gc.collect()
    gc.freeze()  # the loaded motions and the engine are never scanned again: shorter collector pauses
    return zs.serve(svc, session, on_exit=lambda: args.stats and Path(args.stats).write_text(json.dumps(svc.stats(), indent=1)))


if __name__ == "__main__":
    sys.exit(main())
