"""The command line: bad input gives one line and exit code 2; sim reports ground truth."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

CLI = [sys.executable, "-m", "services.cli"]
ROOT = Path(__file__).resolve().parents[1]


def test_motions_check_one_file_resolves_its_folders_references(tmp_path):
    """A correct file checked alone is checked with its folder's set; a dangling `next` still fails."""
    r = subprocess.run(CLI + ["motions", "check", "motions/back.yaml"], capture_output=True, text=True,
                       timeout=60, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split()[:2] == ["ok", "back"] and "ok from_split" not in r.stdout
    lone = tmp_path / "lone.yaml"
    lone.write_text((ROOT / "motions" / "back.yaml").read_text(encoding="utf-8"), encoding="utf-8")
    r = subprocess.run(CLI + ["motions", "check", str(lone)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "unknown motion 'from_split'" in r.stderr


@pytest.mark.parametrize("argv, needle", [
    (["sim", "--scenario", "nope"], "unknown scenario 'nope'"),
    (["run", "--scenario", "back", "--seed", "-1"], "--seed -1: a seed is a non-negative integer"),
    (["sim", "--scenario", "back", "--randomize", "wild"], "unknown randomization profile 'wild'"),
    (["sim", "--scenario", "back", "--slope-deg", "12"], "slope must be within"),
    (["sim", "--scenario", "back", "--friction", "-0.5"], "friction must be a non-negative"),
    (["sim", "--scenario", "back", "--slope-dir", "sideways"], "choose downhill or uphill"),
    (["play", "--getups", "0"], "--getups 0: must be 1..1000"),
    (["play", "--scenario", "standing"], "choose a lying or falling scenario"),
    (["play", "--randomize", "worn"], "unknown randomization profile 'worn'"),
    (["play", "--walk-seconds", "-1"], "--walk-seconds -1: must be within"),
    (["play", "--robots", "0"], "--robots 0: must be 1..1000"),
    (["play", "--robots", "3", "--workers", "0"], "--workers 0: must be at least 1"),
    (["table", "--preset", "everything"], "--preset 'everything': choose from calibration, methods, numerics"),
])
def test_bad_input_one_line_exit_2(argv, needle):
    assert_one_line_error(argv, needle)


def assert_one_line_error(argv, needle):
    r = subprocess.run(CLI + argv, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and needle in lines[0], r.stderr


def test_sim_reports_ground_truth(tmp_path):
    out = tmp_path / "r.json"
    r = subprocess.run(CLI + ["sim", "--scenario", "back", "--seconds", "0.3", "--seed", "2", "--json", str(out),
                              "--snapshots", str(tmp_path / "png")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    for k in ("total_mass_kg", "torso_pitch_deg", "torso_roll_deg", "torso_height_m", "contact_links", "real_time_factor"):
        assert k in d
    assert d["total_mass_kg"] == pytest.approx(5.305, abs=0.001)
    assert d["torso_pitch_deg"] < -60
    assert list((tmp_path / "png").glob("*.png"))


def test_scenarios_lists_all():
    r = subprocess.run(CLI + ["scenarios"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0
    for name in ("standing", "split", "front-on-arm", "fall-back"):
        assert name in r.stdout


def test_motions_check_ok_and_bad_file(tmp_path):
    r = subprocess.run(CLI + ["motions", "check"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "ok back" in r.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nkeyframes:\n- duration: 0.1\n  joints: {LKneePitch: 200}\n")
    r = subprocess.run(CLI + ["motions", "check", str(bad)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "bad.yaml: motion bad: keyframe 0.LKneePitch: angle 200.00 deg outside" in lines[0]


@pytest.mark.parametrize("argv, needle", [
    (["run", "--scenario", "back", "--ablate", "magic"], "--ablate 'magic'"),
    (["evaluate", "--scenario", "back", "--trials", "0"], "--trials 0"),
    (["table", "--scenarios", "front,nowhere", "--trials", "1"], "unknown scenario 'nowhere'"),
    (["evaluate", "--scenario", "back", "--trials", "1", "--solver", "0,3"], "--solver '0,3'"),
    (["table", "--trials", "1", "--solver", "many"], "--solver 'many'"),
    (["evaluate", "--scenario", "back", "--trials", "1", "--physics-step", "0.003"], "--physics-step 0.003"),
    (["bench", "sim", "--seconds", "-1"], "--seconds -1"),
    (["run", "--scenario", "back", "--effort-fraction", "arm=1.5"], "must be within 0.3..1.0"),
    (["evaluate", "--scenario", "back", "--effort-fraction", "wing=0.7"], "unknown class 'wing'"),
    (["evaluate", "--scenario", "back", "--effort-fraction", "arm"], "expected CLASS=FRACTION"),
    (["bench", "sim", "--repeats", "0"], "--repeats 0"),
    (["bench", "sim", "--solver", "15,0"], "--solver '15,0'"),
    (["run", "--scenario", "front", "--first-motion", "cartwheel"], "--first-motion 'cartwheel': no such motion"),
    (["evaluate", "--scenario", "front", "--trials", "1", "--first-motion", "frnt"], "--first-motion 'frnt'"),
])
def test_getup_commands_reject_bad_input(argv, needle):
    assert_one_line_error(argv, needle)


def test_run_writes_trial_json_and_plot(tmp_path):
    out, png = tmp_path / "t.json", tmp_path / "t.png"
    r = subprocess.run(CLI + ["run", "--scenario", "front", "--seed", "4", "--json", str(out), "--plot", str(png)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    for k in ("scenario", "seed", "success", "attempts", "time_to_start_s", "time_to_stand_s", "motions", "aborts",
              "failure", "limit_violations"):
        assert k in d
    assert d["limit_violations"] == 0 and png.stat().st_size > 10000


def test_run_without_aborts_lets_a_failing_attempt_fall(tmp_path):
    """lab front seed 9031 without the methods: its first attempt is aborted with the aborts on
    (not_risen); with --no-aborts it goes on and falls forward with the HipYawPitch open (hip_lag)."""
    out = tmp_path / "t.json"
    r = subprocess.run(CLI + ["run", "--scenario", "front", "--seed", "9031", "--randomize", "lab", "--ablate",
                              "balancer,compensation,conditions", "--no-aborts", "--json", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    assert d["aborts"] == []
    assert d["attempt_outcomes"][0]["outcome"] == "fell" and d["failure_class"] == "hip_lag"


def test_play_prints_the_leg_temperatures_after_each_get_up(tmp_path):
    out = tmp_path / "p.json"
    r = subprocess.run(CLI + ["play", "--getups", "2", "--seed", "3", "--json", str(out)], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    assert [g["index"] for g in d["getups"]] == [1, 2]
    for g in d["getups"]:
        assert set(g["temperatures_C"]) >= {"LKneePitch", "RAnklePitch", "LHipYawPitch"}
    assert d["getups"][1]["temperatures_C"]["LKneePitch"] >= d["getups"][0]["temperatures_C"]["LKneePitch"]


@pytest.mark.parametrize("argv, needle", [
    (["up", "--robots", "0"], "--robots 0: choose 1..64"),
    (["up", "--rules", "spl1999"], "--rules 'spl1999'"),
    (["up", "--scenario", "upside-down"], "--scenario 'upside-down'"),
    (["up", "--falls", "often"], "--falls 'often'"),
    (["up", "--robots", "2", "--sim-processes", "3"], "--sim-processes 3: choose 1..2"),
    (["bench", "loop", "--robots", "2", "--sim-processes", "0"], "--sim-processes 0: choose 1..2"),
    (["bench", "loop", "--capacity", "--robots", "2", "--sim-processes", "3"], "--sim-processes 3: choose 1..2"),
    (["plot", "missing.mcap"], "missing.mcap: no such recording"),
    (["bench", "loop", "--robots", "99"], "--robots 99: choose 1..64"),
    (["controller", "--robot", "R 1"], "robot id 'R 1'"),
    (["controller", "--ablate", "luck"], "--ablate 'luck'"),
    (["supervisor", "--rules", "nope"], "--rules 'nope'"),
    (["supervisor", "--penalty-s", "-1"], "--penalty-s -1"),
    (["sim-service", "--robots", "0"], "--robots 0: choose 1..64"),
    (["sim-service", "--falls", "often"], "--falls 'often'"),
    (["sim-service", "--robots", "2", "--shard", "2/2"], "--shard '2/2': need 0 <= I < K <= --robots (2)"),
    (["monitor", "--zenoh", "nowhere.json5"], "--zenoh nowhere.json5"),
    (["router", "--zenoh", "nowhere.json5"], "--zenoh nowhere.json5"),
    (["monitor", "--connect", "garbage"], "--connect 'garbage': not a Zenoh endpoint"),
    (["controller", "--listen", "nowhere"], "--listen 'nowhere': not a Zenoh endpoint"),
    (["router", "--listen", "7447"], "--listen '7447': not a Zenoh endpoint"),
    (["sim-service", "--seed", "-1"], "--seed -1: a seed is a non-negative integer"),
    (["up", "--seed", "-2"], "--seed -2: a seed is a non-negative integer"),
    (["up", "--ablate", "balancer,luck"], "--ablate 'luck'"),
    (["up", "--rt-priority", "-3"], "--rt-priority -3: choose 1..96"),
    (["bench", "loop", "--rt-priority", "97"], "--rt-priority 97: choose 1..96"),
    (["sim-service", "--rt-priority", "98"], "--rt-priority 98: choose 1..97"),
    (["controller", "--rt-priority", "-1"], "--rt-priority -1: choose 1..97"),
    (["router", "--rt-priority", "99"], "--rt-priority 99: choose 1..97"),
])
def test_services_bad_input_one_line_exit_2(argv, needle):
    assert_one_line_error(argv, needle)


def test_evaluate_runs_a_variant_motion_set_and_rejects_a_bad_one(tmp_path):
    """`evaluate --motions DIR`: a variant is what the campaign plays (a back get-up that aborts
    at once never stands), and a broken set is refused before any trial."""
    import shutil
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "motions"
    variant = tmp_path / "variant"
    shutil.copytree(root, variant)
    text = (variant / "back.yaml").read_text()
    (variant / "back.yaml").write_text(text.replace("pitch: [-180.0, 10.0]", "pitch: [-1.0, 1.0]", 1))
    out = tmp_path / "e.json"
    r = subprocess.run(CLI + ["evaluate", "--scenario", "back", "--trials", "1", "--workers", "1", "--randomize", "none",
                              "--motions", str(variant), "--json", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    assert d["motions_dir"] == str(variant) and d["results"][0]["aborts"]
    assert d["results"][0]["aborts"][0]["motion"] == "back"
    (variant / "back.yaml").write_text(text.replace("duration: 0.3", "duration: soon", 1))
    assert_one_line_error(["evaluate", "--scenario", "back", "--trials", "1", "--motions", str(variant)],
                          "motion set: back.yaml: motion back: keyframe")


def test_first_motion_forces_the_first_decision(tmp_path):
    """`--first-motion front`: the prone robot plays front (which otherwise runs only after a
    failed front_fast) as its first motion, and the campaign records the choice."""
    out = tmp_path / "e.json"
    r = subprocess.run(CLI + ["evaluate", "--scenario", "front", "--trials", "1", "--workers", "1", "--seed", "4",
                              "--first-motion", "front", "--json", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    assert d["first_motion"] == "front"
    assert d["results"][0]["motions"][0] == "front"
    assert d["results"][0]["attempt_outcomes"][0]["motion"].startswith("front ") or \
        d["results"][0]["attempt_outcomes"][0]["motion"] == "front"


def test_up_and_the_demo_report_per_robot_per_attempt_and_a_fall_the_end_cut_short_as_open():
    from services.up import _open_fall, report

    assert "still getting up" in _open_fall("getting_up") and "still down" in _open_fall("fallen")
    assert _open_fall("playing") == _open_fall("penalized") == _open_fall(None) == ""
    robot = {"falls": 3, "getups": 3, "successes": 2, "state": "getting_up", "times_to_start_s": [0.1, 0.1, 0.1],
             "times_to_stand_s": [3.2, 7.9], "penalties": [], "attempts": 4, "attempts_finished": 3,
             "attempts_stood": 2, "first_attempt_successes": 1}
    summary = {"robots": {"r1": robot}, "restarts": {"ctl-r1": 1}, "refused": [], "cpu": None,
               "loop": {"latency_ms": {"p50": 1.0, "p99": 2.0, "max": 5.0}, "late_frames": 0, "missed_requests": 2,
                        "frames": 4000, "lost_frames": 2, "lost_share": 0.0005, "mode": "realtime"}}
    lines = report(summary)
    assert "r1: falls 3, get-ups 3, stood 2; attempts 2/3 stood (1 on the first)" in lines[1]
    assert lines[1].endswith("(the last fall: still getting up at the end)")
    assert "missed requests 2 of 4000" in lines[2] and lines[-1] == "restarted services: {'ctl-r1': 1}"
    assert not any("were lost" in ln for ln in lines), "0.05 % lost: no hint"
    assert "the supervisor reported no robots" in report(dict(summary, robots={}))[1]
