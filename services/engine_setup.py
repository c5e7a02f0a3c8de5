"""Building the controller's engine from the repository's data: motions, joint limits and the
robot's figures, with any ablation. Imports no simulator, so the controller service can use it."""
from __future__ import annotations

from getup_core.engine import COM_REFERENCES, DEFAULT_COM_REFERENCE, EngineConfig, GetUpEngine
from getup_core.keyframes import Motion, without_conditions
from getup_core.kinematics import ArmGeometry, BodyModel

from . import figures as F
from . import motion_loader

ABLATIONS = ("balancer", "compensation", "conditions")


def check_ablate(ablate) -> tuple[str, ...]:
    for a in ablate:
        if a not in ABLATIONS:
            raise ValueError(f"--ablate {a!r}: choose from {', '.join(ABLATIONS)}")
    return tuple(ablate)


def load_engine(ablate: tuple[str, ...] = (), first_motion: str | None = None, aborts: bool = True,
                motions: dict[str, Motion] | None = None, com_reference: str = DEFAULT_COM_REFERENCE) -> GetUpEngine:
    motions = motion_loader.load_dir() if motions is None else motions
    check_ablate(ablate)
    if com_reference not in COM_REFERENCES:
        raise ValueError(f"--com-reference {com_reference!r}: choose from {', '.join(COM_REFERENCES)}")
    if "conditions" in ablate:
        motions = {k: without_conditions(m) for k, m in motions.items()}
    config = EngineConfig(balancer="balancer" not in ablate, compensation="compensation" not in ablate, aborts=aborts,
                          com_reference=com_reference)
    return GetUpEngine(motions, motion_loader.limits(), config, ArmGeometry.from_figures(F.figures()),
                       first_motion=first_motion, body=BodyModel.from_figures(F.figures()))
