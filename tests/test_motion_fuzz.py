"""Fuzz: any malformed motion data gives a MotionError naming its location, never a crash."""
import copy

import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

from getup_core.keyframes import MotionError, parse_motion, resolve_includes
from services import motion_loader

LIM = motion_loader.limits()
BASE = yaml.safe_load((motion_loader.MOTIONS_DIR / "back.yaml").read_text())
FRONT = yaml.safe_load((motion_loader.MOTIONS_DIR / "front.yaml").read_text())
FRONT_FAST = yaml.safe_load((motion_loader.MOTIONS_DIR / "front_fast.yaml").read_text())

scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=8))
values = st.recursive(scalars, lambda c: st.one_of(st.lists(c, max_size=4), st.dictionaries(st.text(max_size=8), c, max_size=4)),
                      max_leaves=8)


def _paths(d, prefix=()):
    if isinstance(d, dict):
        for k, v in d.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield prefix + (i,)
            yield from _paths(v, prefix + (i,))


PATHS = list(_paths(BASE))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(PATHS), values)
def test_corrupting_any_field_fails_cleanly(path, value):
    data = copy.deepcopy(BASE)
    node = data
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    try:
        parse_motion(data, source="fuzz.yaml", limits=LIM)
    except MotionError as e:
        assert str(e).startswith("fuzz.yaml")
        assert "\n" not in str(e)


@settings(max_examples=200, deadline=None)
@given(values)
def test_arbitrary_documents_fail_cleanly(doc):
    try:
        parse_motion(doc, source="any.yaml", limits=LIM)
    except MotionError as e:
        assert str(e).startswith("any.yaml")


INCLUDE_AT = next(i for i, it in enumerate(FRONT["keyframes"]) if "include" in it)


@settings(max_examples=200, deadline=None)
@given(st.one_of(values, st.dictionaries(st.sampled_from(["motion", "from", "to", "x"]),
                                         st.one_of(values, st.sampled_from(["front_fast", "front", "ArmPushing_3",
                                                                            "Stand_11", "Sit_10"])), max_size=4)))
def test_a_corrupted_include_fails_cleanly(value):
    front = copy.deepcopy(FRONT)
    front["keyframes"][INCLUDE_AT] = {"include": value}
    try:
        docs = resolve_includes({"front": front, "front_fast": FRONT_FAST}, {"front": "front.yaml", "front_fast": "ff.yaml"})
        parse_motion(docs["front"], source="front.yaml", limits=LIM)
    except MotionError as e:
        assert str(e).startswith("front.yaml: motion front: ") and "\n" not in str(e)


@settings(max_examples=300, deadline=None)
@given(st.dictionaries(st.sampled_from(["frame", "time", "q", "q_request", "stiffness", "torque", "temperature", "gyro",
                                        "accel", "torso_pitch", "torso_roll", "fsr_left", "fsr_right", "angles"]),
                       values, max_size=14))
def test_wire_messages_decode_or_raise_value_error(d):
    from getup_core.messages import JointRequest, SensorFrame

    for cls in (SensorFrame, JointRequest):
        try:
            cls.from_dict(d)
        except ValueError as e:
            assert str(e)
