"""Helpers for the integration tests over real Zenoh sessions on loopback: each test gets its own
router on a free port, services as separate processes, and a session of its own to watch."""
from __future__ import annotations

import threading
import time
from contextlib import contextmanager
from pathlib import Path

from services import up
from services.bus import session as zs
from services.bus import wire


class Bytes(bytes):
    def to_bytes(self) -> bytes:  # as Zenoh's ZBytes
        return bytes(self)


class Sample:
    """A stand-in for a Zenoh sample (payload, attachment) and for a query reply (ok, err), so a
    service's callback or the bus proxy can be fed without a session."""

    def __init__(self, payload: bytes, attachment: bytes | None = None) -> None:
        self.payload, self.attachment = Bytes(payload), attachment
        self.ok, self.err = self, None


@contextmanager
def system(tmp: Path, services: list[tuple[str, str, list[str]]]):
    """Router + the given (name, module, args) services; yields (system, session)."""
    s = up.System(up.free_port(), Path(tmp))
    s.add("router", "services.bus.router", ["--listen", s.endpoint], bus=False)
    for name, module, args in services:
        s.add(name, module, args)
    s.out.mkdir(parents=True, exist_ok=True)
    s.services[0].start()
    session = zs.open_session(zs.config(connect=[s.endpoint]))
    try:
        yield s, session
    finally:
        session.close()
        s.stop()


def start_all(s, but=("router",)) -> None:
    for svc in s.services:
        if svc.name not in but:
            svc.start()


class Collector:
    """Decoded messages of one kind on a key, with their receipt time."""

    def __init__(self, session, key: str, kind: str) -> None:
        self.items: list[tuple[float, object]] = []
        self.cv = threading.Condition()
        self.kind = kind
        self.sub = session.declare_subscriber(key, self._cb)

    def _cb(self, sample) -> None:
        msg = wire.decode(self.kind, sample.payload.to_bytes())
        with self.cv:
            self.items.append((time.monotonic(), msg))
            self.cv.notify_all()

    def wait_for(self, pred, timeout: float):
        """The first message satisfying pred, waiting up to timeout; None if none came."""
        deadline = time.monotonic() + timeout
        with self.cv:
            while True:
                for t, m in self.items:
                    if pred(m):
                        return t, m
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self.cv.wait(left)


def stats(session, key: str, timeout: float = 5.0) -> dict:
    import json

    for r in session.get(key, timeout=timeout):
        if r.ok is not None:
            return json.loads(r.ok.payload.to_bytes())
    raise AssertionError(f"no stats from {key}")
