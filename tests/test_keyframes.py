"""Motion files: validation with locations, interpolation, blocks, waits, abort bounds, mirroring."""
import math

import numpy as np
import pytest

from getup_core import conditions as C
from getup_core.abort import crossing, interpolate
from getup_core.engine import Player
from getup_core.joints import INDEX, N_MOTORS
from getup_core.keyframes import Bounds, MotionError, check_references, mirrored, parse_motion, without_conditions
from services import motion_loader

LIM = motion_loader.limits()


def motion(keyframes, **kw):
    return {"name": "m", "stiffness": {"all": 0.5}, "keyframes": keyframes, **kw}


def kf(duration=0.1, **kw):
    return {"duration": duration, **kw}


def play(m, obs=None, frames=100, start=None):
    p = Player(parse_motion(m, limits=LIM), np.zeros(N_MOTORS) if start is None else start)
    obs = obs or C.Observation()
    out = []
    for _ in range(frames):
        p.step(obs)
        if p.done:
            break
        out.append((p.request.copy(), p.current().name if p.current() else None, p.waiting))
    return p, out


# ------------------------------------------------------------------ interpolation
def test_linear_interpolation_hits_the_target_on_the_last_frame():
    m = motion([kf(0.05, name="a", joints={"LKneePitch": 50}), kf(0.02, name="b", joints={"LKneePitch": 10})])
    _, out = play(m)
    knee = [math.degrees(r[INDEX["LKneePitch"]]) for r, _, _ in out]
    assert knee[:5] == pytest.approx([10, 20, 30, 40, 50])
    assert knee[5:] == pytest.approx([30, 10])
    assert [n for _, n, _ in out] == ["a"] * 5 + ["b"] * 2


def test_keep_holds_the_previous_target():
    m = motion([kf(0.02, joints={"LKneePitch": 40, "HeadYaw": 10}), kf(0.02, head=[None, 5])])
    _, out = play(m)
    last = out[-1][0]
    assert math.degrees(last[INDEX["LKneePitch"]]) == pytest.approx(40)
    assert math.degrees(last[INDEX["HeadYaw"]]) == pytest.approx(10)
    assert math.degrees(last[INDEX["HeadPitch"]]) == pytest.approx(5)


# ------------------------------------------------------------------ blocks
def _branching():
    return motion([kf(0.01, name="first"),
                   {"if": {"var": "torso_pitch", "max": 40}, "then": [kf(0.01, name="low")],
                    "elif": [{"if": {"var": "torso_pitch", "min": 80}, "then": [kf(0.01, name="high")]}],
                    "else": [kf(0.01, name="middle")]},
                   kf(0.01, name="last")])


@pytest.mark.parametrize("pitch, branch", [(10, "low"), (90, "high"), (60, "middle")])
def test_before_condition_chooses_one_branch(pitch, branch):
    _, out = play(_branching(), C.Observation(torso_pitch=pitch))
    assert [n for _, n, _ in out] == ["first", branch, "last"]


def test_block_without_else_is_skipped_when_false():
    m = motion([kf(0.01, name="a"), {"if": {"var": "arm_error_left", "min": 20}, "then": [kf(0.01, name="backup")]},
                kf(0.01, name="b")])
    _, out = play(m, C.Observation())
    assert [n for _, n, _ in out] == ["a", "b"]
    errors = {3: np.zeros(N_MOTORS)}
    errors[3][INDEX["LShoulderPitch"]] = 30.0
    _, out = play(m, C.Observation(errors=errors))
    assert [n for _, n, _ in out] == ["a", "backup", "b"]


def test_played_remembers_which_branch_this_motion_took():
    """A later block can ask whether an earlier optional keyframe played (front_fast's ReduceVel_7
    after PullFeetUnder); the memory is the player's, so a new motion starts with none."""
    m = motion([{"if": {"var": "torso_pitch", "min": 70}, "then": [kf(0.01, name="pull")]},
                kf(0.01, name="push"),
                {"if": {"var": "torso_pitch", "max": 40}, "then": [kf(0.01, name="low")],
                 "elif": [{"if": {"all": [{"var": "played", "keyframe": "pull", "min": 1}]}, "then": [kf(0.01, name="after_pull")]}],
                 "else": [kf(0.01, name="plain")]}])
    _, out = play(m, C.Observation(torso_pitch=60))
    assert [n for _, n, _ in out] == ["push", "plain"]
    _, out = play(m, C.Observation(torso_pitch=80))
    assert [n for _, n, _ in out] == ["pull", "push", "after_pull"]
    _, out = play(m, C.Observation(torso_pitch=60))  # a fresh player has played nothing
    assert [n for _, n, _ in out] == ["push", "plain"]
    leaf = C.parse({"var": "played", "keyframe": "pull", "min": 1})
    assert C.mirror(leaf) == leaf and C.parse(C.to_dict(leaf)) == leaf
    assert C.keyframe_names(parse_motion(m, limits=LIM).items[2].branches[1].condition) == {"pull"}


# ------------------------------------------------------------------ waits
def test_wait_ends_when_the_condition_holds():
    m = motion([kf(0.01, name="w", wait={"until": {"var": "torso_pitch", "max": 45}, "max": 1.0}), kf(0.01, name="n")])
    p = Player(parse_motion(m, limits=LIM), np.zeros(N_MOTORS))
    obs = C.Observation(torso_pitch=60)
    p.step(obs)  # the keyframe's single frame
    for _ in range(5):
        p.step(obs)
        assert p.waiting
    obs.torso_pitch = 40
    p.step(obs)
    assert p.current().name == "n" and p.ended_wait == "held"


def test_wait_ends_at_its_maximum():
    m = motion([kf(0.01, name="w", wait={"until": {"var": "torso_pitch", "max": 45}, "max": 0.2, "cancel": None}),
                kf(0.01, name="n")])
    p = Player(parse_motion(m, limits=LIM), np.zeros(N_MOTORS))
    obs = C.Observation(torso_pitch=60)
    frames = 0
    while p.current() is None or p.current().name != "n":
        p.step(obs)
        frames += 1
    assert p.ended_wait == "max"
    assert frames == 1 + 20 + 1  # keyframe, 0.2 s of waiting, next keyframe's first frame


def test_wait_is_cancelled_when_the_distance_keeps_growing():
    m = motion([kf(0.01, name="w", wait={"until": {"var": "torso_pitch", "max": 45}, "max": 5.0, "cancel": 8}),
                kf(0.01, name="n")])
    p = Player(parse_motion(m, limits=LIM), np.zeros(N_MOTORS))
    obs = C.Observation(torso_pitch=60)
    p.step(obs)
    steps = 0
    while p.current().name == "w":
        obs.torso_pitch += 1.0  # moving away from the threshold every frame
        p.step(obs)
        steps += 1
    assert p.ended_wait == "cancelled"
    assert steps == 10  # first frame sets the reference, then 9 growing frames exceed 8
    # a distance that shrinks never cancels
    p = Player(parse_motion(m, limits=LIM), np.zeros(N_MOTORS))
    obs = C.Observation(torso_pitch=90)
    p.step(obs)
    for _ in range(50):
        obs.torso_pitch -= 1.0
        p.step(obs)
    assert p.ended_wait == "held"  # reached 45 deg after 45 shrinking frames, never cancelled


# ------------------------------------------------------------------ abort bounds
def test_abort_bounds_interpolate_over_the_keyframe():
    a = Bounds((math.radians(-100), math.radians(100)), (math.radians(-50), math.radians(50)))
    b = Bounds((math.radians(-20), math.radians(40)), (math.radians(-30), math.radians(30)))
    mid = interpolate(a, b, 0.5)
    assert math.degrees(mid.pitch[0]) == pytest.approx(-60)
    assert math.degrees(mid.pitch[1]) == pytest.approx(70)
    assert crossing(mid, math.radians(65), 0) is None
    assert "pitch 75 > 70" in crossing(mid, math.radians(75), 0)
    m = motion([kf(0.1, name="k", abort={"pitch": [-20, 40], "roll": [-30, 30]})],
               abort={"pitch": [-100, 100], "roll": [-50, 50]})
    p = Player(parse_motion(m, limits=LIM), np.zeros(N_MOTORS))
    for _ in range(5):
        p.step(C.Observation())
    assert math.degrees(p.bounds().pitch[1]) == pytest.approx(70)


# ------------------------------------------------------------------ validation
BAD = [
    (motion([kf(0.1, wobble=1)]), "keyframe 0: unknown field 'wobble'"),
    (motion([kf(0.1, joints={"LKnee": 10})]), "keyframe 0.joints.LKnee: unknown joint 'LKnee'"),
    (motion([kf(0.1), kf(0.1, name="x", joints={"LKneePitch": 150})]), "keyframe 1 (x).LKneePitch: angle 150.00 deg outside"),
    (motion([kf(0.004)]), "keyframe 0.duration: 0.004 s is shorter than one 10 ms frame"),
    (motion([kf(0.1, left_leg=[0, 0, 0])]), "keyframe 0.left_leg: expected a list of 6 angles"),
    (motion([kf(0.1, wait={"until": {"var": "nonsense", "max": 1}})]), "keyframe 0.wait.until: condition.var: unknown variable"),
    (motion([kf(0.1, stiffness={"left_arm": 1.5})]), "keyframe 0.stiffness.left_arm: stiffness 1.5 outside 0..1"),
    (motion([kf(0.1, left_leg=[10, 0, 0, 0, 0, 0], right_leg=[5, 0, 0, 0, 0, 0])]), "must equal LHipYawPitch"),
    ({"name": "m", "keyframes": [kf()], "colour": "red"}, "motion: unknown field 'colour'"),
    ({"name": "m"}, "motion: missing field 'keyframes'"),
    (motion([kf(0.1, balance={"setpoint_mm": [0, 0], "pitch": {"p": "high"}})]), "keyframe 0.balance.pitch.p: expected a number"),
    (motion([kf(0.1, balance={"pitch": {"p": 1}})]), "keyframe 0.balance.setpoint_mm: expected [x, y] in mm"),
    (motion([kf(0.1, balance={"setpoint_mm": [0, 900]})]), "keyframe 0.balance.setpoint_mm: [0.0, 900.0] mm is not inside"),
    (motion([kf(0.1, balance={"setpoint_mm": [0, 0], "pitch": {"joints": {"LAnkle": 1}}})]),
     "keyframe 0.balance.pitch.joints.LAnkle: unknown joint 'LAnkle'"),
    (motion([kf(0.1, balance={"setpoint_mm": [0, 0], "roll": {"positive": [10, -1, 1]}})]),
     "keyframe 0.balance.roll.positive: theta and psi must be >= 0"),
    (motion([kf(0.1, balance={"setpoint_mm": [0, 0], "yaw": {}})]), "keyframe 0.balance.yaw: unknown field"),
    (motion([kf(0.1, balance="on")]), "keyframe 0.balance: expected {setpoint_mm"),
    (motion([kf(0.1)], spare_when_hot="HeadYaw"), "motion.spare_when_hot: expected a left or right joint name, got 'HeadYaw'"),
    (motion([kf(0.1)], spare_when_hot="RKnee"), "motion.spare_when_hot: expected a left or right joint name, got 'RKnee'"),
    (motion([kf(0.1)], spare_when_hot=["RKneePitch"]), "motion.spare_when_hot: expected a left or right joint name, got ['RKneePitch']"),
    (motion([kf(0.1)], spare_when_hot="LHipYawPitch"), "motion.spare_when_hot: expected a left or right joint name, got 'LHipYawPitch'"),
    (motion([kf(0.1, compensation={"joint": "LHipPitch"})]), "keyframe 0.compensation: expected a list"),
    (motion([kf(0.1, compensation=[{"joint": "LHipYawPitch", "min": 5, "max": 2, "targets": {"LHipPitch": 1}}])]),
     "keyframe 0.compensation[0]: expected min and max of one sign with |min| < |max|"),
    (motion([kf(0.1, compensation=[{"joint": "LHipYawPitch", "max": 10, "targets": {}}])]),
     "keyframe 0.compensation[0].targets: expected at least one joint"),
    (motion([kf(0.1, compensation=[{"joint": "RHipYawPitch", "max": 10, "targets": {"LHipPitch": 1}}])]),
     "keyframe 0.compensation[0].joint: use LHipYawPitch"),
    (motion([kf(0.1, compensation=[{"joint": "LHipPitch", "max": 10, "targets": {"LHipPitch": 1}}])]),
     "keyframe 0.compensation[0].targets: LHipPitch cannot compensate itself"),
    (motion([kf(0.1, compensation=[{"joint": "LHipPitch", "max": 10, "targets": {"LKneePitch": 1}, "predict": "yes"}])]),
     "keyframe 0.compensation[0].predict: expected true or false"),
    (motion([kf(0.1, name="a"), {"if": {"var": "played", "keyframe": "b", "min": 1}, "then": [kf(0.1)]}]),
     "keyframe 1 (block).if: played: no keyframe 'b' in this motion"),
    (motion([kf(0.1, name="a"), {"if": {"var": "torso_pitch", "max": 1}, "then": [kf(0.1)],
                                 "elif": [{"if": {"var": "played", "keyframe": "a", "min": 1}, "then": [kf(0.1)]},
                                          {"if": {"var": "played", "keyframe": "c", "min": 1}, "then": [kf(0.1)]}]}]),
     "keyframe 1 (block).elif[1].if: played: no keyframe 'c' in this motion"),
    (motion([kf(0.1, name="a", wait={"until": {"var": "played", "keyframe": "z", "min": 1}, "max": 0.5})]),
     "keyframe 0 (a).wait.until: played: no keyframe 'z' in this motion"),
    (motion([{"if": {"var": "played", "min": 1}, "then": [kf(0.1)]}]), "keyframe 0 (block).if: condition.keyframe: expected a keyframe name"),
    (motion([{"if": {"var": "torso_pitch", "keyframe": "a", "min": 1}, "then": [kf(0.1, name="a")]}]),
     "keyframe 0 (block).if: condition.keyframe: not used by 'torso_pitch'"),
]


@pytest.mark.parametrize("data, message", BAD)
def test_validation_errors_name_file_motion_keyframe_and_field(data, message):
    with pytest.raises(MotionError) as e:
        parse_motion(data, source="bad.yaml", limits=LIM)
    assert str(e.value).startswith("bad.yaml: motion m: ")
    assert message in str(e.value)


def test_unknown_next_motion_is_rejected():
    m = parse_motion(motion([kf()], next="nowhere"), source="a.yaml", limits=LIM)
    with pytest.raises(MotionError, match="a.yaml: motion m: motion.next: unknown motion 'nowhere'"):
        check_references({"m": m}, {"m": "a.yaml"})


def test_bad_file_never_replaces_a_good_set(tmp_path):
    for p in motion_loader.MOTIONS_DIR.glob("*.yaml"):
        (tmp_path / p.name).write_text(p.read_text())
    lib = motion_loader.MotionLibrary(tmp_path)
    good = dict(lib.motions)
    (tmp_path / "back.yaml").write_text((tmp_path / "back.yaml").read_text().replace("duration: 0.3", "duration: 0.001", 1))
    assert lib.reload() is False
    assert lib.rejected == 1 and "back.yaml: motion back: keyframe" in lib.last_error
    assert lib.motions == good
    (tmp_path / "back.yaml").write_text((motion_loader.MOTIONS_DIR / "back.yaml").read_text())
    (tmp_path / "broken.yaml").write_text("name: [unclosed")
    assert lib.reload() is False and "broken.yaml" in lib.last_error


def test_shipped_motions_load_and_schema_is_current():
    import json
    motions = motion_loader.load_dir()
    for name in ("front_fast", "front", "back", "from_split", "lying_on_arm", "arm_stretched", "arm_stretched_back", "side_roll",
                 "sit_to_stand", "stand", "split_entry"):
        assert name in motions
    committed = json.loads((motion_loader.MOTIONS_DIR / "schema.json").read_text())
    assert committed == motion_loader.schema(), "motions/schema.json is stale: run `nao-getup motions schema --out motions/schema.json`"


def test_mirroring_twice_is_identity_and_swaps_sides():
    m = motion_loader.load_dir()["lying_on_arm"]
    mm = mirrored(m)
    a, b = m.keyframes()[0], mm.keyframes()[0]
    assert b.targets[INDEX["RShoulderRoll"]] == pytest.approx(-a.targets[INDEX["LShoulderRoll"]])
    assert b.targets[INDEX["RShoulderPitch"]] == pytest.approx(a.targets[INDEX["LShoulderPitch"]])
    back = mirrored(mm).keyframes()[0]
    assert np.allclose(np.nan_to_num(back.targets), np.nan_to_num(a.targets))


def test_mirroring_carries_balance_and_compensation():
    m = motion_loader.load_dir()["from_split"]
    mm = mirrored(m)
    for a, b in zip(m.keyframes(), mm.keyframes()):
        assert (a.balance is None) == (b.balance is None)
        assert len(a.compensation) == len(b.compensation)
        if a.balance is not None:
            assert b.balance == a.balance.mirrored()
            assert b.balance.setpoint == (a.balance.setpoint[0], -a.balance.setpoint[1])
        for ea, eb in zip(a.compensation, b.compensation):
            assert eb == ea.mirrored()
    split = [k for k in mm.keyframes() if k.name == "Splitt_4"][0]
    entry = [e for e in split.compensation if e.joint == "LHipPitch"][0]  # RHipPitch's entry, mirrored
    assert dict(entry.targets) == {"LAnklePitch": 0.52}
    back = mirrored(mm)
    assert [k.balance for k in back.keyframes()] == [k.balance for k in m.keyframes()]
    assert [k.compensation for k in back.keyframes()] == [k.compensation for k in m.keyframes()]


def test_ablation_removes_waits_and_optional_blocks():
    m = without_conditions(motion_loader.load_dir()["back"])
    assert all(k.wait is None for k in m.keyframes())
    names = [k.name for k in m.keyframes()]
    assert "ErrorPhase_12" in names and "ErrorPhase_2" not in names  # the nominal (else) path stays


# ------------------------------------------------------------------------------------ includes
def _named(name, *names):
    return {"name": name, "stiffness": {"all": 0.5}, "keyframes": [kf(0.1, name=n) for n in names]}


def test_an_include_splices_the_named_items_and_parses_as_a_verbatim_copy():
    from getup_core.keyframes import resolve_includes
    a = _named("a", "A0", "A1", "A2", "A3")
    b = {"name": "b", "keyframes": [kf(0.2, name="B0"), {"include": {"motion": "a", "from": "A1", "to": "A2"}},
                                    {"if": {"var": "torso_pitch", "min": 10}, "then": [{"include": {"motion": "a", "from": "A3"}}]}]}
    out = resolve_includes({"a": a, "b": b}, {"a": "a.yaml", "b": "b.yaml"})
    names = [k.name for k in parse_motion(out["b"], limits=LIM).keyframes()]
    assert names == ["B0", "A1", "A2", "A3"]
    copy = {"name": "b", "keyframes": [kf(0.2, name="B0"), kf(0.1, name="A1"), kf(0.1, name="A2"),
                                       {"if": {"var": "torso_pitch", "min": 10}, "then": [kf(0.1, name="A3")]}]}
    assert _content(parse_motion(out["b"], limits=LIM)) == _content(parse_motion(copy, limits=LIM))
    assert out["a"] == a  # the included motion itself is untouched


@pytest.mark.parametrize("item, message", [
    ({"include": {"motion": "nowhere", "from": "A0"}}, "unknown motion 'nowhere'"),
    ({"include": {"motion": "a", "from": "Z"}}, "motion 'a' has no top-level keyframe 'Z'"),
    ({"include": {"motion": "a", "from": "A2", "to": "A0"}}, "no top-level keyframe 'A0' after 'A2'"),
    ({"include": {"motion": "a"}}, "needs motion and from"),
    ({"include": {"motion": "a", "from": "A0", "upto": "A1"}}, "unknown field 'upto'"),
    ({"include": {"motion": "a", "from": "A0"}, "duration": 0.1}, "and nothing else"),
    ({"include": "a"}, "and nothing else"),
    ({"include": {"motion": "b", "from": "B0"}}, "includes itself through b -> b"),
])
def test_a_bad_include_names_file_motion_and_item(item, message):
    from getup_core.keyframes import resolve_includes
    docs = {"a": _named("a", "A0", "A1", "A2"), "b": {"name": "b", "keyframes": [kf(0.1, name="B0"), item]}}
    with pytest.raises(MotionError) as e:
        resolve_includes(docs, {"a": "a.yaml", "b": "b.yaml"})
    assert str(e.value).startswith("b.yaml: motion b: motion.keyframes[1] (include): ") and message in str(e.value)


def test_an_include_cycle_through_two_motions_is_rejected():
    from getup_core.keyframes import resolve_includes
    docs = {"a": {"name": "a", "keyframes": [kf(0.1, name="A0"), {"include": {"motion": "b", "from": "B0"}}]},
            "b": {"name": "b", "keyframes": [kf(0.1, name="B0"), {"include": {"motion": "a", "from": "A0"}}]}}
    with pytest.raises(MotionError, match="includes itself through a -> b -> a"):
        resolve_includes(docs, {"a": "a.yaml", "b": "b.yaml"})


def test_an_unresolved_include_is_an_error_not_a_keyframe():
    with pytest.raises(MotionError, match="keyframe 1 \\(include\\): an include is resolved with the motion set"):
        parse_motion(motion([kf(), {"include": {"motion": "a", "from": "A0"}}]), source="bad.yaml", limits=LIM)


def test_the_retry_front_plays_front_fasts_swing_and_backups_and_mirrors_them():
    motions = motion_loader.load_dir()
    fast, front = motions["front_fast"], motions["front"]
    start = next(i for i, it in enumerate(fast.items) if getattr(it, "name", None) == "ArmPushing_3")
    k = next(i for i, it in enumerate(front.items) if getattr(it, "name", None) == "ArmPushing_3")
    assert len(front.items) - k == len(fast.items) - start
    assert _content(fast.items[start:]) == _content(front.items[k:])
    assert _content(mirrored(fast).items[start:]) == _content(mirrored(front).items[k:])
    assert _content(fast.items[start:]) != _content(mirrored(front).items[k:])


def _content(x):
    """A motion part as plain values, without the keyframe and block numbers (their place in
    their motion): what must match between a motion and the one that includes it."""
    import dataclasses
    if dataclasses.is_dataclass(x):
        return tuple((f.name, _content(getattr(x, f.name))) for f in dataclasses.fields(x) if f.name != "index")
    if isinstance(x, np.ndarray):
        return tuple(np.nan_to_num(x.astype(float), nan=1e9).round(12).tolist())
    if isinstance(x, (list, tuple)):
        return tuple(_content(v) for v in x)
    if isinstance(x, dict):
        return tuple(sorted((k, _content(v)) for k, v in x.items()))
    return x


def test_a_file_that_includes_another_loads_only_with_it(tmp_path):
    (tmp_path / "front.yaml").write_text((motion_loader.MOTIONS_DIR / "front.yaml").read_text())
    with pytest.raises(MotionError, match="front.yaml: motion front: motion.keyframes\\[.*\\] \\(include\\): unknown motion 'front_fast'"):
        motion_loader.load_files([tmp_path / "front.yaml"])
