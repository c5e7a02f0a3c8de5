"""The command line: bad input gives one line and exit code 2; sim reports ground truth."""
import json
import subprocess
import sys

import pytest

CLI = [sys.executable, "-m", "services.cli"]


@pytest.mark.parametrize("argv, needle", [
    (["sim", "--scenario", "nope"], "unknown scenario 'nope'"),
    (["sim", "--scenario", "back", "--randomize", "wild"], "unknown randomization profile 'wild'"),
    (["sim", "--scenario", "back", "--slope-deg", "12"], "slope must be within"),
    (["sim", "--scenario", "back", "--friction", "-0.5"], "friction must be a non-negative"),
    (["sim", "--scenario", "back", "--slope-dir", "sideways"], "choose downhill or uphill"),
])
def test_bad_input_one_line_exit_2(argv, needle):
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
