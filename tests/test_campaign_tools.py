"""The setpoint and bound studies' bookkeeping on a synthetic trace: keyframe ends, mirroring, first attempts."""
import numpy as np

from services.abort_bounds import first_attempt
from services.runner import Trace, keyframe_ends
from services.setpoints import first_attempt_ends


def _tool(name: str):
    """A script of tools/ as a module (tools/ is no package: the scripts run from a checkout)."""
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(name, Path(__file__).resolve().parents[1] / "tools" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _trace():
    tr = Trace()
    rows = [("falling", None, None, 1, None), ("getting_up", "front_fast", "a", 1, None),
            ("getting_up", "front_fast", "a", 1, None), ("getting_up", "front_fast", "b", 1, "front_fast/b: pitch"),
            ("settling", "front_fast", "b", 1, None), ("getting_up", "front (mirrored)", "c", 2, None)]
    for k, (state, motion, kf, attempt, crossing) in enumerate(rows):
        tr.t.append(0.01 * (k + 1))
        tr.state.append(state)
        tr.motion.append(motion)
        tr.keyframe_name.append(kf)
        tr.attempt.append(attempt)
        tr.crossing.append(crossing)
        tr.pitch_imu.append(10.0 * k)
        tr.com_foot.append((float(k), 2.0))
    return tr


def test_keyframe_ends_are_the_last_frame_of_each_keyframe_up_to_a_time():
    tr = _trace()
    assert keyframe_ends(tr, 1.0) == [(2, "front_fast", False, "a"), (3, "front_fast", False, "b"),
                                     (5, "front", True, "c")]
    assert keyframe_ends(tr, 0.045) == [(2, "front_fast", False, "a"), (3, "front_fast", False, "b")]


def test_setpoint_data_come_from_a_first_attempt_that_stood_only():
    tr = _trace()
    stood = {"attempt_outcomes": [{"outcome": "stood", "end": 0.055}], "seed": 1}
    ends = first_attempt_ends(stood, tr)
    assert set(ends) == {("front_fast", "a"), ("front_fast", "b")}
    assert np.allclose(ends[("front_fast", "b")][0], [3.0, 2.0])
    assert first_attempt_ends({"attempt_outcomes": [{"outcome": "aborted", "end": 0.055}]}, tr) == {}
    mirrored = first_attempt_ends({"attempt_outcomes": [{"outcome": "stood", "end": 1.0}]}, tr)
    assert np.allclose(mirrored[("front", "c")][0], [5.0, -2.0])  # y mirrored back


def test_a_bound_study_attempt_names_its_first_crossing():
    a = first_attempt({"attempt_outcomes": [{"outcome": "fell", "motion": "front_fast", "end": 0.055}], "seed": 3}, _trace())
    assert a["first_crossing"] == "front_fast/b" and not a["stood"]
    assert a["ends"] == {"front_fast/a": 20.0, "front_fast/b": 30.0}


def test_writing_setpoints_keeps_the_files_comments_and_refuses_a_bad_value(tmp_path):
    """`setpoints --write` edits only the setpoint values: comments and anchors stay, and a value
    the validator rejects never replaces the good file."""
    import shutil

    import pytest
    import yaml

    from getup_core.keyframes import MotionError
    from services import motion_loader
    from services.setpoints import write

    for p in motion_loader.MOTIONS_DIR.glob("*.yaml"):
        shutil.copy(p, tmp_path / p.name)
    path = tmp_path / "from_split.yaml"
    before = path.read_text()
    names = [kf.name for kf in motion_loader.load_dir(tmp_path)["from_split"].keyframes() if kf.balance is not None]
    write("from_split", [{"keyframe": names[0], "setpoint": [-12.34, 5.0]}], tmp_path)
    after = path.read_text()
    kf = next(k for k in motion_loader.load_dir(tmp_path)["from_split"].keyframes() if k.name == names[0])
    assert tuple(kf.balance.setpoint) == (-12.3, 5.0)
    assert [ln for ln in before.splitlines() if "#" in ln] == [ln for ln in after.splitlines() if "#" in ln]
    assert len(before.splitlines()) == len(after.splitlines())
    changed = [(a, b) for a, b in zip(before.splitlines(), after.splitlines()) if a != b]
    assert len(changed) == 1 and "[-12.3, 5.0]" in changed[0][1]
    with pytest.raises(MotionError, match="setpoint_mm"):
        write("from_split", [{"keyframe": names[0], "setpoint": [900.0, 0.0]}], tmp_path)
    assert path.read_text() == after and not list(tmp_path.glob(".*.new"))
    with pytest.raises(MotionError, match="no balance.setpoint_mm"):
        write("from_split", [{"keyframe": "NoSuchKeyframe", "setpoint": [0.0, 0.0]}], tmp_path)
    assert yaml.safe_load(after)["name"] == "from_split"


def test_a_setpoint_is_written_to_every_keyframe_of_that_name(tmp_path):
    """front_fast has a ReduceVel_7 in two branches (after PullFeetUnder and not); runs pool their
    ends by name, so a write must reach both, not silently only the last."""
    import shutil

    from services import motion_loader
    from services.setpoints import write

    for p in motion_loader.MOTIONS_DIR.glob("*.yaml"):
        shutil.copy(p, tmp_path / p.name)
    before = [k for k in motion_loader.load_dir(tmp_path)["front_fast"].keyframes() if k.name == "ReduceVel_7"]
    assert len(before) == 2
    write("front_fast", [{"keyframe": "ReduceVel_7", "setpoint": [3.0, -1.0]}], tmp_path)
    after = [k for k in motion_loader.load_dir(tmp_path)["front_fast"].keyframes() if k.name == "ReduceVel_7"]
    assert [tuple(k.balance.setpoint) for k in after] == [(3.0, -1.0), (3.0, -1.0)]
    from getup_core.joints import INDEX
    ankle = INDEX["LAnklePitch"]
    assert [round(float(k.targets[ankle]), 4) for k in after] == [round(float(k.targets[ankle]), 4) for k in before]


def test_keyframe_paths_reads_the_optional_keyframes_from_the_motions():
    """tools/keyframe_paths.py names a path by the keyframes inside optional blocks, per motion:
    front_fast's PullFeetUnder, both ReduceVel_7 branches and the Reswing backup count, its
    top-level keyframes do not (even where another motion has the same name inside a block)."""
    from services import motion_loader

    mod = _tool("keyframe_paths")
    optional = mod.optional_keyframes(motion_loader.load_dir())
    fast = {n for m, n in optional if m == "front_fast"}
    assert fast == {"PullFeetUnder", "ArmsPushBack", "ReduceVel_6", "ReduceVel_7", "Reswing_2", "Reswing_3", "Reswing_4"}
    top = {it.name for it in motion_loader.load_dir()["front_fast"].items if hasattr(it, "name")}
    assert not fast & top


def test_the_com_foot_oracle_feeds_the_truth_and_undoes_its_patch():
    """tools/truth_oracle.py: while patched the engine's CoM_foot is the simulator's truth of
    the frame it was given; afterwards the engine and the robot are as they were."""
    from getup_core.engine import GetUpEngine
    from services.engine_setup import load_engine
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    mod = _tool("truth_oracle")
    before = (SimRobot.step, SimRobot.reset, GetUpEngine.estimate_com_foot)
    undo = mod.with_true_com_foot()
    robot, engine = SimRobot(), load_engine()
    try:
        frame = robot.reset(TrialSpec(scenario="standing", seed=3, profile="lab"))
        for _ in range(5):
            frame = robot.step(engine.step(frame)[0])
        assert np.array_equal(engine.estimate_com_foot(frame), np.asarray(robot.sim.true_com_foot(), float))
    finally:
        undo()
        robot.close()
    assert (SimRobot.step, SimRobot.reset, GetUpEngine.estimate_com_foot) == before


def test_the_angles_oracle_swaps_the_torso_angles_and_undoes_its_patch():
    """tools/truth_oracle.py --oracle angles / angles_decisions: the frames carry the simulator's
    true torso angles; with decisions_only the balancer's CoM_foot is still computed from the
    fused ones (which differ from the truth: the test could tell them apart)."""
    import dataclasses
    import math

    from getup_core.engine import GetUpEngine
    from services.engine_setup import load_engine
    from services.robot import SimRobot
    from services.sim.factory import TrialSpec

    mod = _tool("truth_oracle")
    before = (SimRobot.step, SimRobot.reset, GetUpEngine.estimate_com_foot)
    for decisions_only in (False, True):
        fused: dict = {}
        undo = mod.with_true_angles(decisions_only, fused)
        robot, engine = SimRobot(), load_engine()
        try:
            frame = robot.reset(TrialSpec(scenario="front", seed=3, profile="lab"))
            for _ in range(5):
                frame = robot.step(engine.step(frame)[0])
            assert (frame.torso_pitch, frame.torso_roll) == tuple(float(a) for a in robot.sim.true_angles())
            fp, fr = fused["angles"]
            assert abs(fp - frame.torso_pitch) + abs(fr - frame.torso_roll) > math.radians(0.01)
            fused_frame = dataclasses.replace(frame, torso_pitch=fp, torso_roll=fr)
            assert not np.array_equal(before[2](engine, frame), before[2](engine, fused_frame))
            want = before[2](engine, fused_frame if decisions_only else frame)
            assert np.array_equal(engine.estimate_com_foot(frame), want)
        finally:
            undo()
            robot.close()
        assert (SimRobot.step, SimRobot.reset, GetUpEngine.estimate_com_foot) == before


def test_failure_conditions_bins_each_seed_once_and_names_a_bad_file(tmp_path, capsys):
    """tools/failure_conditions.py: a seed held by two campaigns counts once (the later one), the
    slope along the heading is slope * cos(direction), and a file that is no campaign is named in
    a one-line error with exit code 2."""
    import json

    mod = _tool("failure_conditions")

    def trial(seed, cls, mu, slope, direction, ankle=None):
        weak = {} if ankle is None else {"RAnklePitch": ankle}
        return {"seed": seed, "failure_class": cls,
                "condition": {"friction": mu, "slope_deg": slope, "slope_dir_deg": direction, "weak_joints": weak}}

    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps({"results": [trial(1, None, 0.5, 1.0, 0.0), trial(2, "tipped_back", 1.0, 2.0, 180.0, 0.8)]}))
    b.write_text(json.dumps({"results": [trial(1, "arm_not_forward", 0.5, 1.0, 0.0)]}))
    rows = {r[0]: r for r in mod.load([str(a), str(b)])}
    assert rows[1][1] == "arm_not_forward" and rows[2][1] == "tipped_back"
    assert abs(rows[2][2]["slope along the heading [deg]"] + 2.0) < 1e-9 and rows[2][2]["weaker ankle pitch strength"] == 0.8
    lines = mod.table(list(rows.values()), "friction", (0.0, 0.7, 9.0), ["tipped_back", "arm_not_forward"])
    assert lines[1:] == ["  0 .. 0.7: 1, 1 (100.0%), 0, 1", "  0.7 .. 9: 1, 1 (100.0%), 1, 0"]
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    assert mod.main([str(a), str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0]


def test_trace_trial_prints_measured_over_requested_and_refuses_an_unknown_joint(capsys):
    """tools/trace_trial.py: a line names the keyframe and its wait, the true pitch and the ground
    contacts, each joint as measured/requested in degrees, and the self-contacts' forces; an
    unknown joint is a one-line error and exit code 2 (before any simulator is built)."""
    import math

    from getup_core.joints import INDEX
    from getup_core.messages import Status
    from tests.helpers import frame, truth

    tt = _tool("trace_trial")
    f = frame()
    f.q[INDEX["RKneePitch"]], f.q_request[INDEX["RKneePitch"]] = math.radians(80.0), math.radians(-6.0)
    st = Status(state="getting_up", motion="front_slow", keyframe_name="Pike_4", waiting_for="torso_pitch <= 30")
    out = tt.line(f, st, truth(t=1.5, height=0.14, pitch_deg=131.0, contacts=("Head", "l_ankle")),
                  ["RKneePitch"], INDEX, [("LBicep", "LTibia", 26.0)])
    assert out.startswith(" 1.50 front_slow:Pike_4 wait[torso_pitch <= 30] pitch= 131.0 z=0.140 ground=Head,l_ankle")
    assert "RKneePitch=80/-6" in out and out.endswith("| self LBicep-LTibia:26N")
    assert tt.main(["--joints", "RKneePitch,NoSuchJoint"]) == 2
    assert "NoSuchJoint" in capsys.readouterr().err


def test_service_cpu_measures_a_service_under_the_replayed_stream(tmp_path):
    """tools/service_cpu.py: the supervisor under one robot's replayed stream uses some CPU and
    switches context (the figures themselves are the machine's; docs/services.md)."""
    import json
    import sys

    sys.path.insert(0, "tools")
    import service_cpu

    out = tmp_path / "cpu.json"
    assert service_cpu.main(["--service", "supervisor", "--robots", "1", "--seconds", "2", "--warmup", "3",
                             "--json", str(out)]) == 0
    d = json.loads(out.read_text())
    assert d["service"] == "supervisor" and 0 < d["cpu_share"] < 2 and d["context_switches_per_s"] > 50
    assert service_cpu.main(["--service", "supervisor", "--robots", "0"]) == 2
