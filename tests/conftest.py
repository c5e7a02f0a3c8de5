import numpy as np
import pytest

from getup_core.messages import JointRequest


@pytest.fixture
def rig():
    """A simulator with the torso pinned 0.6 m above the floor, no sensor noise."""
    from services.sim.profiles import Condition, nominal_play
    from services.sim.simulator import SimConfig, Simulator

    made = []

    def make(condition: Condition | None = None, noise: bool = False):
        cond = condition or Condition(play=nominal_play())
        sim = Simulator(SimConfig(condition=cond, sensor_noise=noise), rng=np.random.default_rng(0))
        sim.pin_torso()
        made.append(sim)
        return sim

    yield make
    for s in made:
        s.close()


def run(sim, angles, stiffness, frames):
    """Hold one request for `frames` frames; return the list of sensor frames."""
    req = JointRequest(np.asarray(angles, float), np.asarray(stiffness, float))
    return [sim.step(req) for _ in range(frames)]
