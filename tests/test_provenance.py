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
