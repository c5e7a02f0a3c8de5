"""A preset takes a row that another preset already ran with the same provenance, and only then."""
import json
import shutil
from pathlib import Path

from services import provenance as P
from services import report as R
from services.engine_setup import EngineOptions
from services.motion_loader import MOTIONS_DIR
from services.sim.factory import TrialSpec


def test_a_shared_row_is_run_once_and_a_changed_one_again(tmp_path, monkeypatch):
    shared = R.PresetRow("none sitting", "sitting", "none", "validation", "-")
    other = R.PresetRow("none sitting, conditions ablated", "sitting", "none", "validation", "-", ("conditions",))
    monkeypatch.setitem(R.PRESETS, "a", (shared,))
    monkeypatch.setitem(R.PRESETS, "b", (shared, other))
    monkeypatch.setitem(R.PRESET_DEFAULTS, "a", (1, 500))
    monkeypatch.setitem(R.PRESET_DEFAULTS, "b", (1, 500))
    calls = []
    real = R.evaluate

    def counting(spec, trials, **kw):
        calls.append((spec.scenario, kw["options"].ablate))
        return real(spec, trials, **{**kw, "progress": False})

    monkeypatch.setattr(R, "evaluate", counting)
    R.preset_table("a", workers=1, out=str(tmp_path))
    R.preset_table("b", workers=1, out=str(tmp_path))
    assert calls == [("sitting", ()), ("sitting", ("conditions",))]  # the shared row ran once
    a = json.loads((tmp_path / "a" / "none_sitting.json").read_text())
    b = json.loads((tmp_path / "b" / "none_sitting.json").read_text())
    assert a == b and a["provenance"]["trials"] == 1
    R.preset_table("b", workers=1, out=str(tmp_path), fresh=True)
    assert len(calls) == 4  # --fresh runs every row


def test_out_naming_the_preset_folder_itself_writes_there(tmp_path, monkeypatch):
    """`--out results/methods` for the methods preset writes to results/methods/, not to a nested
    results/methods/methods/, and reuses the rows it finds there."""
    row = R.PresetRow("none sitting", "sitting", "none", "validation", "-")
    monkeypatch.setitem(R.PRESETS, "a", (row,))
    monkeypatch.setitem(R.PRESET_DEFAULTS, "a", (1, 500))
    calls = []
    real = R.evaluate
    monkeypatch.setattr(R, "evaluate", lambda spec, trials, **kw: calls.append(1) or real(spec, trials, **{**kw, "progress": False}))
    R.preset_table("a", workers=1, out=str(tmp_path))
    R.preset_table("a", workers=1, out=str(tmp_path / "a"))
    assert not (tmp_path / "a" / "a").exists()
    assert (tmp_path / "a" / "none_sitting.json").exists() and len(calls) == 1
    assert R.preset_folder("results", "methods") == Path("results", "methods")
    assert R.preset_folder("results/methods", "methods") == Path("results", "methods")


def test_the_fingerprint_follows_every_motion_file(tmp_path):
    variant = tmp_path / "m"
    shutil.copytree(MOTIONS_DIR, variant)
    assert P.fingerprint(str(variant)) == P.fingerprint()
    f = variant / "stand.yaml"
    f.write_text(f.read_text() + "\n# a comment is a change\n")
    assert P.fingerprint(str(variant)) != P.fingerprint()
    spec, opts = TrialSpec(scenario="back"), EngineOptions()
    assert P.provenance(spec, opts, 5) != P.provenance(spec, opts, 6)
    assert P.provenance(spec, opts, 5) != P.provenance(TrialSpec(scenario="back", seed=1), opts, 5)
    assert P.index(Path(tmp_path)) == {}


def test_a_rows_first_motion_reaches_the_engine_and_its_provenance(tmp_path, monkeypatch):
    """A preset row that starts with another motion (the slow Front's rows) runs with it, and is
    not taken for the plain row of the same robots."""
    plain = R.PresetRow("none sitting", "sitting", "none", "validation", "-")
    other = R.PresetRow("none sitting, stand first", "sitting", "none", "validation", "-", first_motion="stand")
    monkeypatch.setitem(R.PRESETS, "a", (plain, other))
    monkeypatch.setitem(R.PRESET_DEFAULTS, "a", (1, 500))
    seen = []

    def fake(spec, trials, **kw):
        seen.append(kw["options"].first_motion)
        return _fake(kw["options"])

    monkeypatch.setattr(R, "evaluate", fake)
    R.preset_table("a", workers=1, out=str(tmp_path))
    assert seen == [None, "stand"]
    a = json.loads((tmp_path / "a" / "none_sitting.json").read_text())
    b = json.loads((tmp_path / "a" / "none_sitting_stand_first.json").read_text())
    assert b["provenance"]["options"]["first_motion"] == "stand" and a["provenance"]["options"]["first_motion"] is None


def _fake(options):
    """A campaign summary with just what preset_row reads, and the provenance preset_table keys on."""
    return {"per_attempt_rate": 1.0, "attempts_total": 1, "first_attempt_rate": 1.0, "first_attempt_successes": 1,
            "trials": 1, "first_attempt_ci95": [0.2, 1.0], "successes": 1, "fell_after_standing": 0,
            "failure_classes": {}, "success_within_2_attempts": 1,
            "provenance": P.provenance(TrialSpec(scenario="sitting", seed=500), options, 1)}


def test_every_services_module_a_campaign_imports_is_fingerprinted():
    """The fingerprint covers only the services files a trial runs (services/provenance.py); a module
    that the campaign commands import and the fingerprint missed would let a changed trial pass for
    a committed one. Checked in a fresh interpreter, so that this test's own imports do not count."""
    import subprocess
    import sys
    code = ("import sys, services.evaluate, services.abort_bounds, services.setpoints, services.runner, services.play\n"
            "print('\\n'.join(m.__file__ for k, m in sys.modules.items() if k.split('.')[0] == 'services'))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(P.__file__).parent.parent).stdout.split()
    covered = {p.resolve() for p in P._services_files()}
    loaded = {Path(f).resolve() for f in out}
    assert loaded and loaded <= covered, sorted(str(p) for p in loaded - covered)
    # and the services' processes are not in it: changing the monitor leaves campaigns current
    assert (Path(P.__file__).parent / "monitor_service.py").resolve() not in covered
