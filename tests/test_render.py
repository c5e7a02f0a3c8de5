"""Snapshots laid out as one contact sheet (services/sim/render.py), and a trial that writes one."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from services.sim.render import contact_sheet  # noqa: E402


def _png(path, rgb, w=40, h=30):
    plt.imsave(path, np.tile(np.asarray(rgb, float), (h, w, 1)))
    return path


def test_the_sheet_puts_each_snapshot_in_its_cell_in_time_order(tmp_path):
    colours = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (0, 1, 1)]
    paths = [_png(tmp_path / f"s{i}.png", c) for i, c in enumerate(colours)]
    out = contact_sheet(paths, tmp_path / "sheet.png", columns=3, scale=1.0)
    im = plt.imread(str(out))[:, :, :3]
    assert im.shape[:2] == (60, 120), "2 rows of 30 px, 3 columns of 40 px"
    for i, c in enumerate(colours):
        row, col = divmod(i, 3)
        assert im[row * 30 + 15, col * 40 + 20] == pytest.approx(c, abs=0.02), f"snapshot {i}"
    assert im[45, 100] == pytest.approx((1, 1, 1), abs=0.02), "the empty sixth cell stays blank"


def test_no_snapshots_is_an_error_not_an_empty_image(tmp_path):
    with pytest.raises(ValueError, match="no snapshots"):
        contact_sheet([], tmp_path / "sheet.png")


def test_a_trial_with_snapshots_writes_its_sheet_beside_them(tmp_path):
    from services.runner import run_trial
    from services.sim.factory import TrialSpec

    run_trial(TrialSpec(scenario="back", seed=1), snapshots=str(tmp_path), max_seconds=0.3)
    assert len(list(tmp_path.glob("back_0*.png"))) == 2 and (tmp_path / "back_sheet.png").exists()


def test_sim_with_snapshots_writes_its_sheet_too(tmp_path):
    from services.cli import main

    assert main(["sim", "--scenario", "back", "--seconds", "0.3", "--snapshots", str(tmp_path)]) == 0
    assert len(list(tmp_path.glob("back_0*.png"))) == 3, "t=0, 0.25 s and the end"
    assert (tmp_path / "back_sheet.png").exists()
