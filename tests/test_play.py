"""`nao-getup play`: heat from use, and the campaign that pools attempts by the legs' heat."""
from __future__ import annotations

from services import play as P


def _rec(index: int, hottest: int, outcomes: list[str]) -> P.GetUpRecord:
    temps = {j: 40 for j in P.LEG_JOINTS}
    temps["RKneePitch"] = hottest
    attempts = [{"motion": "back", "outcome": o} for o in outcomes]
    return P.GetUpRecord(index, 0.0, outcomes[-1] == "stood", attempts, dict(temps), dict(temps))


def test_band_edges():
    assert P.band_name(69) == "<70"
    assert P.band_name(70) == "70-90"
    assert P.band_name(99) == "90-100"
    assert P.band_name(100) == "100-110"
    assert P.band_name(110) == "110-114"
    assert P.band_name(113) == "110-114"
    assert P.band_name(114) == ">=114"


def test_by_band_counts_every_attempt_in_the_band_of_the_start_heat():
    recs = [_rec(1, 50, ["stood"]), _rec(2, 114, ["aborted", "stood"]), _rec(3, 116, ["fell", "aborted", "stood"]),
            _rec(4, 95, ["timeout"])]
    bands = P.by_band(recs)
    assert bands["<70"] == {"getups": 1, "first_attempts_stood": 1, "attempts": 1, "attempts_stood": 1,
                            "per_attempt_rate": 1.0, "per_attempt_ci95": bands["<70"]["per_attempt_ci95"]}
    hot = bands[">=114"]
    assert (hot["getups"], hot["first_attempts_stood"], hot["attempts"], hot["attempts_stood"]) == (2, 0, 5, 2)
    assert hot["per_attempt_rate"] == 0.4
    assert bands["90-100"]["per_attempt_rate"] == 0.0
    assert bands["100-110"]["attempts"] == 0 and bands["100-110"]["per_attempt_rate"] is None
    assert [P.GetUpRecord.from_dict(r.to_dict()) for r in recs] == recs


def test_play_heats_the_legs_between_get_ups_and_judges_each_by_ground_truth():
    recs = P.play(2, seed=1, profile="none", walk_s=900.0)
    assert [len(r.attempts) >= 1 for r in recs] == [True, True]
    first, second = (P.hottest(r) for r in recs)
    assert second >= first + 15  # a quarter of an hour of walking-like load in between
    assert all(a["outcome"] in ("stood", "aborted", "fell", "fell_after_standing", "timeout")
               for r in recs for a in r.attempts)
    assert all(("failure_class" in a) == (a["outcome"] != "stood") for r in recs for a in r.attempts)


def test_campaign_pools_the_robots_and_does_not_depend_on_workers():
    one = P.campaign(2, 1, seed=3, workers=1, profile="lab")
    two = P.campaign(2, 1, seed=3, workers=2, profile="lab")
    assert one == two
    assert one["getups"] == 2 and set(one["per_robot"]) == {"3", "4"}
    assert one["attempts"] == sum(r["summary"]["attempts"] for r in one["per_robot"].values())
    assert one["attempts"] == sum(b["attempts"] for b in one["by_band"].values())
