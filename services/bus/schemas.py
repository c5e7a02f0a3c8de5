"""JSON Schemas of the messages, for recordings and live views (Foxglove reads them) and for
docs/services.md. They describe the same fields `getup_core/messages.py` checks on decode."""
from __future__ import annotations

from getup_core.joints import N_MOTORS
from getup_core.messages import EVENT_KINDS, ROBOT_STATES, STATES


def _arr(n: int, desc: str = "") -> dict:
    return {"type": "array", "items": {"type": "number"}, "minItems": n, "maxItems": n, "description": desc}


def _opt(schema: dict) -> dict:
    return {"anyOf": [schema, {"type": "null"}]}


NUM = {"type": "number"}
INT = {"type": "integer"}
STR = {"type": "string"}

SCHEMAS = {
    "sensor_frame": {"title": "nao.SensorFrame", "type": "object", "properties": {
        "frame": INT, "time": NUM, "torso_pitch": NUM, "torso_roll": NUM,
        "q": _arr(N_MOTORS, "measured joint angles [rad]"), "q_request": _arr(N_MOTORS, "request in effect [rad]"),
        "stiffness": _arr(N_MOTORS), "torque": _arr(N_MOTORS, "[N m]"), "temperature": _arr(N_MOTORS, "[deg C]"),
        "gyro": _arr(3, "[rad/s]"), "accel": _arr(3, "[m/s^2]"), "fsr_left": _arr(4, "[N]"), "fsr_right": _arr(4, "[N]")}},
    "joint_request": {"title": "nao.JointRequest", "type": "object", "properties": {
        "frame": INT, "angles": _arr(N_MOTORS, "[rad]"), "stiffness": _arr(N_MOTORS, "[0..1]")}},
    "getup_status": {"title": "nao.GetUpStatus", "type": "object", "properties": {
        "state": {"type": "string", "enum": list(STATES)}, "motion": _opt(STR), "keyframe": _opt(INT),
        "keyframe_name": _opt(STR), "waiting_for": _opt(STR), "attempt": INT, "last_abort": _opt(STR),
        "situation": _opt(STR), "frame_errors": INT, "stale_frames": INT, "lost_frames": INT, "frame": INT,
        "time": NUM, "com_foot": _opt(_arr(2, "[mm]")), "setpoint": _opt(_arr(2, "[mm]")),
        "balance_out": _opt(_arr(2, "[deg]")), "hip_comp": NUM}},
    "ground_truth": {"title": "nao.GroundTruth", "type": "object", "properties": {
        "frame": INT, "time": NUM, "torso_position": _arr(3, "[m]"), "torso_quaternion": _arr(4, "x y z w"),
        "torso_pitch": NUM, "torso_roll": NUM, "com": {"type": "array", "items": _opt(NUM)},
        "contact_links": {"type": "array", "items": STR}, "torso_angular_velocity": _arr(3, "[rad/s]"),
        "com_foot": _opt(_arr(2, "[mm]")), "disturbed": {"type": "boolean"}}},
    "supervisor_event": {"title": "nao.SupervisorEvent", "type": "object", "properties": {
        "robot": STR, "time": NUM, "kind": {"type": "string", "enum": list(EVENT_KINDS)}, "detail": STR,
        "penalty_s": NUM}},
    "referee_state": {"title": "nao.RefereeState", "type": "object", "properties": {
        "time": NUM, "rules": STR, "team_penalties": INT, "robots": {"type": "object", "additionalProperties": {
            "type": "object", "properties": {"state": {"type": "string", "enum": list(ROBOT_STATES)},
                                             "penalized_until": _opt(NUM), "falls": INT, "penalties": INT}}}}},
}

TOPIC_KIND = {"sensors": "sensor_frame", "joint_request": "joint_request", "getup/status": "getup_status",
              "truth": "ground_truth", "supervisor/events": "supervisor_event", "referee/state": "referee_state"}
