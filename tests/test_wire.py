"""The wire format and the message schemas: round trips, and every bad message rejected with a
one-line error naming the message and the field."""
import math

import msgpack
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from getup_core.messages import GroundTruth, JointRequest, RefereeState, RobotReferee, Status, SupervisorEvent
from services.bus import wire
from services.bus.keys import Keys
from tests.helpers import frame

N = 25


def truth():
    return GroundTruth(time=1.5, torso_position=np.array([0.1, 0.2, 0.3]), torso_quaternion=np.array([0, 0, 0, 1.0]),
                       torso_pitch=0.1, torso_roll=-0.1, com=np.full(3, np.nan), contact_links=("l_ankle",),
                       frame=150, com_foot=(1.0, -2.0), disturbed=True)


MESSAGES = {
    "sensor_frame": frame(10, 5, n=7, t=0.07),
    "joint_request": JointRequest(np.zeros(N), np.ones(N) * 0.5, 7),
    "getup_status": Status(state="getting_up", motion="back", keyframe=3, keyframe_name="Sit_2", attempt=2,
                           frame=7, time=0.07, com_foot=(3.0, 4.0), setpoint=(1.0, 0.0), balance_out=(0.5, 0.0)),
    "ground_truth": truth(),
    "supervisor_event": SupervisorEvent("r1", 12.0, "penalty", "did not start", 45.0),
    "referee_state": RefereeState(3.0, "spl2024", {"r1": RobotReferee("penalized", 48.0, 1, 1)}, 1),
}


@pytest.mark.parametrize("kind", list(MESSAGES))
def test_round_trip_is_exact(kind):
    msg = MESSAGES[kind]
    back = wire.decode(kind, wire.encode(kind, msg))
    a, b = msg.to_dict(), back.to_dict()
    assert msgpack.packb(a) == msgpack.packb(b)  # bit for bit, NaN included


@pytest.mark.parametrize("kind", list(MESSAGES))
def test_wrong_kind_version_and_garbage_are_rejected(kind):
    good = wire.encode(kind, MESSAGES[kind])
    other = "joint_request" if kind != "joint_request" else "sensor_frame"
    with pytest.raises(wire.WireError, match="message kind"):
        wire.decode(other, good)
    d = msgpack.unpackb(good)
    d["v"] = 99
    with pytest.raises(wire.WireError, match="schema version 99"):
        wire.decode(kind, msgpack.packb(d))
    with pytest.raises(wire.WireError, match="not msgpack"):
        wire.decode(kind, b"\xc1garbage")
    with pytest.raises(wire.WireError, match="not a msgpack map"):
        wire.decode(kind, msgpack.packb([1, 2, 3]))
    with pytest.raises(wire.WireError, match="exceeds"):
        wire.decode(kind, b"\x00" * (wire.MAX_PAYLOAD + 1))


@pytest.mark.parametrize("kind, field, value, match", [
    ("sensor_frame", "q", [0.0] * 3, "'q' has shape"),
    ("sensor_frame", "gyro", [float("nan")] * 3, "'gyro' has a non-finite"),
    ("sensor_frame", "stiffness", [1.5] * N, "'stiffness' out of range"),
    ("sensor_frame", "frame", -3, "'frame' is not an integer"),
    ("sensor_frame", "torso_pitch", "up", "'torso_pitch' is not a number"),
    ("joint_request", "angles", [7.0] * N, "'angles' out of range"),
    ("joint_request", "stiffness", ["a"] * N, "'stiffness' is not a list of numbers"),
    ("getup_status", "state", "dancing", "'state' = 'dancing'"),
    ("getup_status", "attempt", 1.5, "'attempt' is not an integer"),
    ("ground_truth", "contact_links", [1, 2], "contact_links"),
    ("ground_truth", "torso_quaternion", [0, 0, 0, 2.0], "out of range"),
    ("supervisor_event", "kind", "party", "'kind' = 'party'"),
    ("referee_state", "robots", [1], "'robots' is not a mapping"),
])
def test_bad_fields_name_message_and_field(kind, field, value, match):
    d = msgpack.unpackb(wire.encode(kind, MESSAGES[kind]))
    d[field] = value
    with pytest.raises(wire.WireError, match=match) as e:
        wire.decode(kind, msgpack.packb(d))
    assert "\n" not in str(e.value)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(list(MESSAGES)), st.binary(max_size=300))
def test_fuzz_random_bytes_never_escape_as_other_errors(kind, payload):
    try:
        wire.decode(kind, payload)
    except wire.WireError:
        pass


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(list(MESSAGES)), st.data())
def test_fuzz_mutated_fields_are_rejected_or_valid(kind, data):
    d = msgpack.unpackb(wire.encode(kind, MESSAGES[kind]))
    key = data.draw(st.sampled_from(sorted(k for k in d if k not in ("v", "msg"))))
    d[key] = data.draw(st.one_of(st.none(), st.booleans(), st.integers(-2**63, 2**63 - 1), st.floats(), st.text(max_size=5),
                                 st.lists(st.floats(), max_size=30)))
    try:
        msg = wire.decode(kind, msgpack.packb(d))
    except wire.WireError:
        return
    for v in msg.to_dict().values():  # what passes is well-formed
        if isinstance(v, float) and kind != "ground_truth":
            assert math.isfinite(v)


def test_attachment_round_trip_and_malformed():
    assert wire.read_attachment(wire.attachment(5, 123)) == (5, 123)
    assert wire.read_attachment(b"short") is None
    assert wire.read_attachment(None) is None


def test_keys_under_a_prefix_and_robot_ids_checked():
    k = Keys("field-a")
    assert k.sensors("r1") == "field-a/nao/r1/sensors"
    assert k.alive("r1", "controller") == "field-a/nao/r1/alive/controller"
    assert k.referee() == "field-a/referee/state"
    assert k.split("field-a/nao/r7/getup/status") == ("r7", "getup/status")
    assert Keys().joint_request("r2") == "nao/r2/joint_request"
    for bad in ("R1", "r/1", "*", "", "r" * 40):
        with pytest.raises(ValueError, match="robot id"):
            Keys().sensors(bad)
    with pytest.raises(ValueError, match="key prefix"):
        Keys("a/**")


def test_drops_count_per_key():
    d = wire.Drops("t", log_first=1)
    d.drop("nao/r1/sensors", "bad")
    d.drop("nao/r1/sensors", "bad")
    d.drop("referee/state", "bad")
    assert d.total == 3 and d.to_dict()["dropped_by_key"] == {"nao/r1/sensors": 2, "referee/state": 1}
