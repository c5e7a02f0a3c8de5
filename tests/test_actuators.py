"""The simulated joints are as weak, slow, delayed, loose and heat-limited as configured."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from getup_core.joints import INDEX, N_MOTORS
from getup_core.messages import JointRequest
from services.sim.actuators import ActuatorParams, Actuators
from services.sim.thermal import heat_limit
from services.sim.profiles import TRANSPORT_DELAY_FRAMES, Condition, nominal_play
from tests.conftest import run

ARM_FORWARD = np.zeros(N_MOTORS)  # zero pose: arms straight forward, horizontal: gravity loads ShoulderPitch
SP = INDEX["LShoulderPitch"]


def _stiff(v):
    return np.full(N_MOTORS, v)


def _sag_deg(frames, j=SP):
    return math.degrees(frames[-1].q[j])  # + = arm moved down (pitch axis y, gravity pulls it down)


def test_low_stiffness_sags_under_a_load_held_at_full_stiffness(rig):
    strong = _sag_deg(run(rig(), ARM_FORWARD, _stiff(1.0), 150))
    weak = _sag_deg(run(rig(), ARM_FORWARD, _stiff(0.2), 150))
    assert abs(strong) < 1.0, f"at stiffness 1 the arm should hold, sagged {strong:.2f} deg"
    assert weak > 30.0, f"at stiffness 0.2 the arm should sag a lot, sagged {weak:.2f} deg"


def test_torque_reading_is_the_static_gravity_torque(rig):
    """The current-based torque estimate of a joint holding the arm out equals m g r of the arm."""
    sim = rig(Condition(play=np.zeros(N_MOTORS)))
    f = run(sim, ARM_FORWARD, _stiff(1.0), 150)[-1]
    c = sim.client
    axis_x = c.getLinkState(sim.robot, sim.joint_index["LShoulderPitch"])[4][0]
    gravity_torque = 0.0
    for name in ("LShoulder", "LBicep", "LElbow", "LForeArm", "l_wrist", "l_gripper"):
        link = sim.link_index[name]
        gravity_torque += c.getDynamicsInfo(sim.robot, link)[0] * 9.81 * (c.getLinkState(sim.robot, link)[0][0] - axis_x)
    assert gravity_torque > 0.3  # the arm really is loaded
    assert -f.torque[SP] == pytest.approx(gravity_torque, rel=0.02)


@pytest.mark.parametrize("extra, joint", [(0, "HeadYaw"), (2, "HeadYaw"), (0, "LHand"), (2, "RHand")])
def test_measured_delay_equals_configured(rig, extra, joint):
    """Also for the hands, which the simulator moves itself (KINEMATIC_JOINTS)."""
    cond = Condition(play=np.zeros(N_MOTORS), extra_delay_frames=extra)
    sim = rig(cond)
    j = INDEX[joint]
    run(sim, np.zeros(N_MOTORS), _stiff(1.0), 30)
    target = np.zeros(N_MOTORS)
    target[j] = math.radians(10)
    frames = run(sim, target, _stiff(1.0), 20)
    moved = [k for k, f in enumerate(frames) if abs(math.degrees(f.q[j])) > 0.05]
    assert moved[0] == TRANSPORT_DELAY_FRAMES + extra
    # total lag (dead time + servo) to 63 % of the step: 30-40 ms for the nominal robot
    if extra == 0:
        y = np.array([math.degrees(f.q[j]) for f in frames]) / 10.0
        k = int(np.argmax(y >= 0.632))
        t63 = (k - 1 + (0.632 - y[k - 1]) / (y[k] - y[k - 1]) + 1) * 10.0  # frame k ends at (k+1)*10 ms
        assert 30.0 <= t63 <= 40.0, f"63 % rise after {t63:.1f} ms"


def test_play_is_a_dead_band(rig):
    loose = Condition(play=nominal_play())
    loose.play[SP] = math.radians(6.0)
    tight = Condition(play=np.zeros(N_MOTORS))
    sag_loose = _sag_deg(run(rig(loose), ARM_FORWARD, _stiff(1.0), 100))
    sag_tight = _sag_deg(run(rig(tight), ARM_FORWARD, _stiff(1.0), 100))
    assert abs(sag_tight) < 0.5
    assert sag_loose == pytest.approx(3.0, abs=0.6), "a loaded joint sits half the play short, on the load's side"


def test_heat_limits_stiffness_and_softens_a_loaded_joint(rig):
    assert heat_limit(np.array([50.0]))[0] == 1.0
    assert heat_limit(np.array([90.0]))[0] == pytest.approx(0.7)
    assert heat_limit(np.array([120.0]))[0] == 0.0
    cool = Condition(play=nominal_play())
    hot = Condition(play=nominal_play())
    hot.start_temperature[SP] = 116.0  # heat limit about 0.2
    f_cool = run(rig(cool), ARM_FORWARD, _stiff(1.0), 150)
    f_hot = run(rig(hot), ARM_FORWARD, _stiff(1.0), 150)
    assert abs(_sag_deg(f_cool)) < 1.0
    assert _sag_deg(f_hot) > 30.0
    assert f_hot[-1].stiffness[SP] < 0.3 and f_cool[-1].stiffness[SP] == 1.0
    # holding the load warms the joint; an unloaded joint (head yaw) does not
    t0 = f_cool[0].temperature
    more = run(rig(cool), ARM_FORWARD, _stiff(1.0), 600)
    sim_temp = more[-1]
    assert sim_temp.temperature[SP] >= t0[SP]


def test_temperature_rises_under_load():
    from services.sim.actuators import ActuatorParams, Actuators
    act = Actuators(ActuatorParams.nominal(), Condition())
    load = np.zeros(N_MOTORS)
    load[SP] = 1.5  # N m, above the continuous torque
    for _ in range(6000):  # 60 s
        act.end_frame(load ** 2)
    assert act.temperature[SP] > 40.0
    assert act.temperature[INDEX["HeadYaw"]] == pytest.approx(30.0)


def test_hip_yaw_pitch_coupling_holds_under_load(rig):
    sim = rig()
    target = np.zeros(N_MOTORS)
    target[INDEX["LHipYawPitch"]] = math.radians(-40)
    target[INDEX["LHipPitch"]] = target[INDEX["RHipPitch"]] = math.radians(-60)
    run(sim, target, _stiff(1.0), 100)
    q = sim.client.getJointState(sim.robot, sim.joint_index["LHipYawPitch"])[0]
    r = sim.client.getJointState(sim.robot, sim.joint_index["RHipYawPitch"])[0]
    assert math.degrees(q) == pytest.approx(-40, abs=2.0)
    # one motor, the right joint tied by a gear constraint: its solver residual stays below 1 deg
    assert math.degrees(r - q) == pytest.approx(0.0, abs=1.0)


def test_stuck_joint_does_not_move_under_load(rig):
    cond = Condition(play=nominal_play())
    cond.stuck_threshold[SP] = 0.2  # stuck while the load exceeds 20 % of its effort
    sim = rig(cond)
    target = ARM_FORWARD.copy()
    target[SP] = math.radians(-60)  # lifting the arm against gravity
    frames = run(sim, target, _stiff(1.0), 100)
    assert abs(math.degrees(frames[-1].q[SP])) < 3.0, "the stuck joint should not lift the arm"
    free = run(rig(), target, _stiff(1.0), 100)
    assert math.degrees(free[-1].q[SP]) < -55.0


def test_defective_sensor_freezes_the_reading(rig):
    cond = Condition(play=nominal_play())
    cond.sensor_defect[INDEX["LElbowRoll"]] = True
    sim = rig(cond)
    target = np.zeros(N_MOTORS)
    target[INDEX["LElbowRoll"]] = math.radians(-60)
    frames = run(sim, target, _stiff(1.0), 60)
    true = sim.true_joint_angles()[INDEX["LElbowRoll"]]
    assert math.degrees(true) == pytest.approx(-60, abs=3)
    assert abs(math.degrees(frames[-1].q[INDEX["LElbowRoll"]] - frames[0].q[INDEX["LElbowRoll"]])) < 0.01


def _law(play_deg: float):
    """The actuator law alone (no physics): every joint with `play_deg` of play, target 0, stiffness 1."""
    from services.sim.actuators import ActuatorParams, Actuators

    act = Actuators(ActuatorParams.nominal(), Condition(play=np.full(N_MOTORS, math.radians(play_deg))))
    act.reset_hold(np.zeros(N_MOTORS), np.ones(N_MOTORS))
    act.begin_frame()
    return act


def test_dead_band_is_free_inside_and_engaged_at_the_edge_under_an_outward_load():
    act = _law(2.0)
    half = math.radians(1.0)
    t = act._target  # the request clipped to each joint's limits
    q = t - 0.5 * half  # inside the band
    zero = np.zeros(N_MOTORS)
    v, cap = act.substep(q, zero, zero)
    assert np.all(v == 0.0) and np.allclose(cap, act.p.friction)  # free: gear friction only
    # at the edge (the link sagged onto it), the motor pushed towards the target last substep:
    # the load pushes outward, the gear is in contact and the servo holds it there
    q_edge = t - 0.95 * half
    pushing_in = np.full(N_MOTORS, 0.1)  # motor torque towards the target (+)
    v, cap = act.substep(q_edge, zero, pushing_in)
    assert np.all(v != 0.0), "engaged: the servo law drives the link (to the edge), it is not left free"
    # the same place with the load reversed (the motor pulled outward): free again, so the link
    # can move back into the band instead of being held at the edge
    v, cap = act.substep(q_edge, zero, -pushing_in)
    assert np.all(v == 0.0) and np.allclose(cap, act.p.friction)
    # outside the band: driven back to the near edge
    v, cap = act.substep(t - 2 * half, zero, zero)
    assert np.all(v > 0.0)


def _gear_gaps_during_back_getup(solver, physics_step=0.005):
    """Max HipYawPitch gear residual [deg] and boosted physics steps over a back get-up in lockstep."""
    from services.runner import load_engine
    from services.sim import scenarios as S
    from services.sim.factory import TrialSpec, build

    engine = load_engine()
    sim, start, _ = build(TrialSpec(scenario="back", seed=0, solver=solver, physics_step=physics_step))
    try:
        f = sim.step(JointRequest(start.pose, S.get("back").hold))
        worst = 0.0
        for _ in range(450):
            req, _ = engine.step(f)
            f = sim.step(req)
            worst = max(worst, math.degrees(sim.gear_residual()))
        return worst, sim.boosted_steps, sim.physics_steps
    finally:
        sim.close()


def test_adaptive_sweeps_keep_the_hip_yaw_pitch_gear_closed_during_a_get_up():
    """The default solver adds non-contact sweeps while the gear is open; one fixed sweep leaves it
    open about three times as far on the same get-up (0.7 against 1.9 deg when written). At the 5 ms
    step that `--physics-step 0.005` still offers: at the default 2.5 ms this get-up keeps the gear
    within the tolerance without a boost (test_the_gear_stays_closed_at_the_default_step)."""
    from services.sim.simulator import GEAR_TOLERANCE_DEG

    adaptive, boosted, steps = _gear_gaps_during_back_getup(None)
    fixed, fixed_boosted, _ = _gear_gaps_during_back_getup((15, 1))
    assert 0 < boosted < steps / 2, "boosts only part of the time"
    assert fixed_boosted == 0
    assert adaptive < 1.2
    assert fixed > 2 * adaptive and fixed > 2 * GEAR_TOLERANCE_DEG


def test_the_gear_stays_closed_at_the_default_step():
    adaptive, boosted, steps = _gear_gaps_during_back_getup(None, physics_step=None)
    assert adaptive < 1.2 and boosted < steps / 2


_vec = st.lists(st.floats(-5.0, 5.0), min_size=N_MOTORS, max_size=N_MOTORS).map(np.array)


@settings(max_examples=200, deadline=None)
@given(q=_vec, qd=_vec, load=_vec, stiffness=st.floats(0.0, 1.0), play_deg=st.floats(0.0, 6.0))
def test_servo_law_stays_within_its_physical_bounds(q, qd, load, stiffness, play_deg):
    """Whatever the state: never faster than NAOqi's velocity limit, never more torque than
    stiffness x effort (or gear friction), and a free or stuck joint is not driven."""
    cond = Condition(play=np.full(N_MOTORS, math.radians(play_deg)),
                     stuck_threshold=np.where(np.arange(N_MOTORS) % 7 == 0, 0.4, np.inf))
    act = Actuators(ActuatorParams.nominal(), cond)
    act.reset_hold(np.zeros(N_MOTORS), np.full(N_MOTORS, stiffness))
    act.begin_frame()
    v, cap = act.substep(q, qd, load)
    p = act.p
    assert np.all(np.abs(v) <= p.velocity_limit)
    assert np.all(cap >= p.friction - 1e-12)
    assert np.all(cap <= np.maximum(stiffness * p.effort, p.friction) + 1e-12)
    assert np.all(v[act.stuck] == 0.0)
    inside = (np.abs(act._target - q) <= act._half) & (load * (act._target - q) <= 0.0) & ~act.stuck
    assert np.all(v[inside] == 0.0) and np.all(cap[inside] == p.friction[inside])


def test_adaptive_sweeps_bookkeeping():
    """Boost for BOOST_STEPS steps after a residual above the tolerance, count the boosted steps;
    a fixed sweep count never changes."""
    from services.sim.simulator import BOOST_INNER_ITERATIONS, BOOST_STEPS, SOLVER_INNER_ITERATIONS, AdaptiveSweeps

    a = AdaptiveSweeps()
    small, large = 0.5 * a.tolerance, 2.0 * a.tolerance
    assert a.now == SOLVER_INNER_ITERATIONS and a.after_step(small) is None
    assert a.after_step(large) == BOOST_INNER_ITERATIONS
    for _ in range(BOOST_STEPS - 1):
        assert a.after_step(small) is None  # still boosted
    assert a.after_step(small) == SOLVER_INNER_ITERATIONS
    assert (a.steps, a.boosted) == (BOOST_STEPS + 2, BOOST_STEPS)
    f = AdaptiveSweeps(fixed=2)
    assert f.now == 2 and f.after_step(large) is None and f.boosted == 0 and f.steps == 1


def test_kinematic_hand_is_not_driven_at_stiffness_zero_and_stays_within_its_limits(rig):
    sim = rig(Condition(play=np.zeros(N_MOTORS)))
    h = INDEX["LHand"]
    target = np.zeros(N_MOTORS)
    target[h] = 5.0  # beyond the limit: the request is clipped, the hand stops at the limit
    stiff = _stiff(1.0)
    frames = run(sim, target, stiff, 40)
    lo, hi = sim.params.lower[h], sim.params.upper[h]
    assert lo <= sim.true_joint_angles()[h] <= hi
    assert math.degrees(frames[-1].q[h]) == pytest.approx(math.degrees(hi), abs=0.5)
    stiff[h] = 0.0
    target[h] = 0.0
    frames = run(sim, target, stiff, 20)
    assert math.degrees(frames[-1].q[h]) == pytest.approx(math.degrees(hi), abs=0.5), "unpowered: it stays"


def test_bullet_hand_rotors_are_free_and_synced_for_a_snapshot(rig):
    """Bullet's hand joints are free rotors (no motor, no stop) that do not feed back into the
    readings; `sync_kinematic_joints` puts them at the hand's state before anything looks."""
    sim = rig(Condition(play=np.zeros(N_MOTORS)))
    target = np.zeros(N_MOTORS)
    target[INDEX["LHand"]] = 0.6
    target[INDEX["LWristYaw"]] = 1.2  # the wrist turns about the hand's axis: the free rotor lags
    frames = run(sim, target, _stiff(1.0), 60)
    c = sim.client
    bullet = c.getJointState(sim.robot, sim._kin_ids[0])[0]
    hand = sim._kin_q[0]
    assert bullet < sim.params.lower[INDEX["LHand"]] - 0.5, "the rotor stays behind the turning wrist, past the hand's stop"
    assert frames[-1].q[INDEX["LHand"]] == pytest.approx(0.6, abs=0.01), "the reading is the hand's"
    sim.sync_kinematic_joints()
    assert c.getJointState(sim.robot, sim._kin_ids[0])[0] == pytest.approx(hand, abs=1e-12)


def _one_dof(inertia: float, load: float, steps: int = 600, dt: float = 0.005, j: int = SP):
    """The servo law on one joint of a 1-dimensional body, applied as Bullet applies it: a velocity
    motor that reaches its target within the step if its cap allows, else pushes with the cap."""
    act = Actuators(ActuatorParams.nominal(), Condition(play=np.zeros(N_MOTORS)))
    act.reset_hold(np.full(N_MOTORS, 0.1), np.ones(N_MOTORS))
    act.begin_frame()
    q, qd, applied = np.zeros(N_MOTORS), np.zeros(N_MOTORS), np.zeros(N_MOTORS)
    for _ in range(steps):
        v, cap = act.substep(q, qd, applied)
        need = inertia * (v[j] - qd[j]) / dt + load
        tau = min(max(need, -cap[j]), cap[j])
        qd[j] += (tau - load) * dt / inertia
        q[j] += qd[j] * dt
        applied[j] = tau
    return q[j], act.gain[j], act.full_torque[j]


# (inertia [kg m^2], load as a fraction of the joint's torque): what a NAO's links carry. A forearm
# and hand (3e-5) carry a few hundredths of a N m, an arm (5e-3) up to about half its shoulder's
# torque, a leg (0.05) and the body on a leg joint (0.5) up to 90 %.
PHYSICAL = [(3e-5, 0.0), (3e-5, 0.03), (5e-4, 0.0), (5e-4, 0.1), (5e-3, 0.0), (5e-3, 0.3), (5e-3, 0.6),
            (0.05, 0.0), (0.05, 0.3), (0.05, 0.9), (0.5, 0.0), (0.5, 0.3), (0.5, 0.9)]


@pytest.mark.parametrize("inertia, load_fraction", PHYSICAL)
def test_servo_law_settles_where_the_pd_law_does_for_light_and_heavy_links(inertia, load_fraction):
    """Whatever the link (a forearm to the body on a leg joint): the joint settles load / K short
    of its target, as the PD law torque = K e - D qd does. Outside these pairs the law has known
    limits (docs/robot-model.md): a very light link under a large load, and an arm near its cap,
    cycle around the set point."""
    _, K, full = _one_dof(inertia, 0.0, steps=1)
    load = load_fraction * full
    q, K, _ = _one_dof(inertia, load)
    assert q == pytest.approx(0.1 - load / K, abs=2e-4)


def test_looking_leaves_the_trial_as_it_was(tmp_path):
    """Looking must not change what is seen: the snapshot syncs Bullet's free hand rotors for the
    picture and puts the world back (syncing alone had changed dr seeds' outcomes)."""
    from services.sim.factory import TrialSpec, build
    from services.sim.render import snapshot

    def roll(shots: bool, look=None):
        sim, start, _ = build(TrialSpec(scenario="front", seed=5, profile="dr"))
        target = np.array(start.pose, float)
        target[INDEX["LWristYaw"]], target[INDEX["RWristYaw"]] = 1.2, -1.2  # the rotors lag the turning wrists
        req = JointRequest(target, _stiff(1.0))
        try:
            for k in range(120):
                if shots and k % 20 == 10:
                    snapshot(sim, tmp_path / f"s{k}.png")
                if look is not None:
                    look(sim)
                sim.step(req)
            return sim.true_joint_angles(), np.asarray(sim.torso_pose()[0])
        finally:
            sim.close()
    (q0, p0), (q1, p1) = roll(False), roll(True)
    assert len(list(tmp_path.glob("s*.png"))) == 6
    assert np.array_equal(q0, q1) and np.array_equal(p0, p1)
    # Reading the truth's CoM, CoM_foot and sole corners every frame (traces, the bus's truth
    # detail, bench kinematics) asks Bullet for fresh link frames: the same trial too.
    q2, p2 = roll(False, look=lambda sim: (sim.ground_truth(with_com=True), sim.true_com_foot()))
    assert np.array_equal(q0, q2) and np.array_equal(p0, p2)
