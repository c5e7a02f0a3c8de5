"""The league's rules as a pure referee (getup_core/rules.py), on synthetic observations."""
import pytest

from getup_core import rules as R


def obs(t, fallen=True, at_rest=False, upright=False, getting_up=False, attempt=0, gave_up=False, disturbed=False):
    return R.Observation(t, fallen, at_rest, upright, getting_up, attempt, gave_up, disturbed)


def run(ref, robot, seq):
    out = []
    for o in seq:
        out += ref.step(robot, o)
    return out


def kinds(events):
    return [e.kind for e in events]


def test_current_rules_penalise_a_robot_that_never_starts_5_s_after_rest():
    ref = R.Referee(R.get("spl2024"))
    ev = run(ref, "r1", [obs(0.0), obs(0.5, at_rest=True)] + [obs(0.5 + 0.1 * k, at_rest=True) for k in range(1, 50)])
    assert kinds(ev) == ["fall"], "not yet: 4.9 s after rest"
    ev = ref.step("r1", obs(5.6, at_rest=True))
    assert kinds(ev) == ["penalty"] and ev[0].penalty_s == 45.0 and "within 5 s" in ev[0].detail
    assert ref.robots["r1"].state == "penalized"
    assert kinds(ref.step("r1", obs(50.0))) == []
    assert kinds(ref.step("r1", obs(50.6))) == ["returned"]
    assert ref.robots["r1"].state == "playing"


def test_starting_in_time_and_standing_counts_a_success_with_its_times():
    ref = R.Referee(R.get("spl2024"))
    seq = [obs(0.0), obs(1.0, at_rest=True), obs(2.0, getting_up=True, attempt=1)]
    seq += [obs(2.0 + 0.1 * k, getting_up=True, attempt=1) for k in range(1, 30)]
    seq += [obs(5.0 + 0.1 * k, fallen=False, upright=True) for k in range(0, 11)]
    ev = run(ref, "r1", seq)
    assert kinds(ev) == ["fall", "started", "attempt", "stood"]
    rec = ref.robots["r1"]
    assert rec.times_to_start == [pytest.approx(1.0)] and rec.times_to_stand == [pytest.approx(3.0)]
    assert rec.successes == 1 and rec.state == "playing" and not rec.penalties


def test_the_summary_tells_a_fall_still_open_at_the_end_from_a_finished_one():
    ref = R.Referee(R.get("spl2024"))
    run(ref, "r1", [obs(0.0), obs(1.0, at_rest=True), obs(2.0, getting_up=True, attempt=1)])
    s = ref.robots["r1"].summary()
    assert (s["falls"], s["getups"], s["successes"], s["state"]) == (1, 1, 0, "getting_up")
    run(ref, "r1", [obs(5.0 + 0.1 * k, fallen=False, upright=True) for k in range(11)])
    assert ref.robots["r1"].summary()["state"] == "playing"
    run(ref, "r2", [obs(0.0)])
    assert ref.robots["r2"].summary()["state"] == "fallen"


def test_two_failed_attempts_are_penalised_three_allowed_when_disturbed():
    ref = R.Referee(R.get("spl2024"))
    ev = run(ref, "a", [obs(0.0, at_rest=True), obs(1.0, getting_up=True, attempt=1), obs(3.0, getting_up=True, attempt=2)])
    assert "penalty" not in kinds(ev), "one failed attempt is allowed"
    ev = ref.step("a", obs(5.0, getting_up=True, attempt=3))
    assert kinds(ev)[-1] == "penalty" and "2 failed attempts" in ev[-1].detail
    # the same with a push during the get-up: a third attempt is allowed
    ref = R.Referee(R.get("spl2024"))
    seq = [obs(0.0, at_rest=True), obs(1.0, getting_up=True, attempt=1), obs(1.5, getting_up=True, attempt=1, disturbed=True),
           obs(3.0, getting_up=True, attempt=2), obs(5.0, getting_up=True, attempt=3)]
    assert "penalty" not in kinds(run(ref, "a", seq))
    ev = ref.step("a", obs(7.0, getting_up=True, attempt=3, gave_up=True))
    assert kinds(ev)[-1] == "penalty" and "allowed 3" in ev[-1].detail


def test_giving_up_ends_the_last_attempt():
    ref = R.Referee(R.get("spl2024"))
    run(ref, "a", [obs(0.0, at_rest=True), obs(1.0, getting_up=True, attempt=1), obs(3.0, getting_up=True, attempt=2)])
    ev = ref.step("a", obs(4.0, gave_up=True))
    assert kinds(ev) == ["penalty"]


@pytest.mark.parametrize("name, seconds", [("spl2018", (45, 55, 65, 65)), ("spl2017", (45, 50, 55, 55))])
def test_legacy_rules_want_a_stand_within_20_s_and_grow_the_penalty_per_team(name, seconds):
    ref = R.Referee(R.get(name))
    got = []
    for i, robot in enumerate(("r1", "r2", "r3", "r4")):
        t0 = 100.0 * i
        ev = run(ref, robot, [obs(t0), obs(t0 + 1, at_rest=True)] + [obs(t0 + 1 + k, getting_up=True, attempt=1) for k in range(1, 20)])
        assert "penalty" not in kinds(ev), "no start rule and no attempt rule in the legacy rules"
        ev = ref.step(robot, obs(t0 + 20.5, getting_up=True, attempt=1))
        assert kinds(ev) == ["penalty"] and "20 s" in ev[0].detail
        got.append(ev[0].penalty_s)
    assert tuple(got) == seconds
    assert ref.state(400.0).team_penalties == 4


def test_unknown_rules_name_is_an_error():
    with pytest.raises(ValueError, match="--rules 'spl1999'"):
        R.get("spl1999")
