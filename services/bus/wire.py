"""The wire format: versioned msgpack, one schema per message (getup_core/messages.py), and the
attachment that carries the sequence number and the send time.

    payload    = msgpack map {"v": SCHEMA_VERSION, "msg": <message kind>, ...message fields...}
    attachment = 16 bytes: sequence number (u64 little-endian), send time (u64 ns, CLOCK_MONOTONIC)

`decode` checks the size, the msgpack, the version, the kind and then every field (the message's
`from_dict`); anything wrong raises WireError with one line naming the message and the field.
`Drops` counts what a service dropped, per key, and logs the first few of each kind of error.
msgpack keeps float64 exactly, so a frame over the bus equals the frame in-process bit for bit.
"""
from __future__ import annotations

import logging
import struct
import time
from collections import Counter

import msgpack

from getup_core.messages import MESSAGES, SCHEMA_VERSION

MAX_PAYLOAD = 64 * 1024  # [bytes] a sensor frame is about 1.5 KB
# the simulator's commands (`nao/<robot>/sim/cmd`, `sim/reset`), checked by the simulator service:
# {"cmd": "reset", "spec": {SIM_SPEC_FIELDS...}} | {"cmd": "stand"} | {"cmd": "push", "side": front|back, "impulse": N s}
SIM_CMDS = ("reset", "stand", "push")
SIM_SPEC_FIELDS = ("scenario", "seed", "profile", "slope_deg", "slope_dir", "friction", "sensor_noise")
_ATT = struct.Struct("<QQ")
log = logging.getLogger("nao.wire")


class WireError(ValueError):
    pass


def encode(kind: str, msg) -> bytes:
    d = msg.to_dict() if hasattr(msg, "to_dict") else dict(msg)
    d["v"] = SCHEMA_VERSION
    d["msg"] = kind
    return msgpack.packb(d, use_bin_type=True)


def decode_raw(payload: bytes, kind: str | None = None) -> dict:
    """The checked envelope as a dict (fields not yet checked)."""
    if len(payload) > MAX_PAYLOAD:
        raise WireError(f"{kind or 'message'}: payload of {len(payload)} bytes exceeds {MAX_PAYLOAD}")
    try:
        d = msgpack.unpackb(payload, raw=False, strict_map_key=True)
    except Exception as e:  # msgpack raises several types (ExtraData, FormatError, ValueError...)
        raise WireError(f"{kind or 'message'}: not msgpack ({type(e).__name__})") from None
    if not isinstance(d, dict):
        raise WireError(f"{kind or 'message'}: not a msgpack map")
    if d.get("v") != SCHEMA_VERSION:
        raise WireError(f"{kind or 'message'}: schema version {d.get('v')!r}, expected {SCHEMA_VERSION}")
    if kind is not None and d.get("msg") != kind:
        raise WireError(f"{kind}: message kind {d.get('msg')!r}")
    return d


def decode(kind: str, payload: bytes):
    d = decode_raw(payload, kind)
    d = {k: v for k, v in d.items() if k not in ("v", "msg")}
    try:
        return MESSAGES[kind].from_dict(d)
    except ValueError as e:
        raise WireError(str(e)) from None


def attachment(seq: int, t_ns: int | None = None) -> bytes:
    return _ATT.pack(seq & 0xFFFFFFFFFFFFFFFF, time.monotonic_ns() if t_ns is None else t_ns)


def read_attachment(att) -> tuple[int, int] | None:
    """(seq, send time ns) or None when missing or malformed."""
    if att is None:
        return None
    b = att.to_bytes() if hasattr(att, "to_bytes") else bytes(att)
    if len(b) != _ATT.size:
        return None
    return _ATT.unpack(b)


class Drops:
    """Dropped messages, counted per key; the first `log_first` errors of each key are logged."""

    def __init__(self, role: str, log_first: int = 5) -> None:
        self.role = role
        self.by_key: Counter = Counter()
        self.last_error: str | None = None
        self.log_first = log_first

    def drop(self, key: str, error: Exception | str) -> None:
        self.by_key[str(key)] += 1
        self.last_error = f"{key}: {error}"
        if self.by_key[str(key)] <= self.log_first:
            log.error("%s: dropped a message on %s: %s", self.role, key, error)

    def decode(self, kind: str, sample):
        """The checked message of a Zenoh sample, or None after dropping and counting it."""
        try:
            return decode(kind, sample.payload.to_bytes())
        except WireError as e:
            self.drop(sample.key_expr, e)
            return None

    @property
    def total(self) -> int:
        return sum(self.by_key.values())

    def to_dict(self) -> dict:
        return {"dropped": self.total, "dropped_by_key": dict(self.by_key), "last_error": self.last_error}
