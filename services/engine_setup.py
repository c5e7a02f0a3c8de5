"""Building the controller's engine from the repository's data: motions, joint limits and the
robot's figures, with any ablation. Imports no simulator, so the controller service can use it."""
from __future__ import annotations

from dataclasses import dataclass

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


@dataclass(frozen=True)
class EngineOptions:
    """How a run builds its engine: every knob in one value, checked once where it is made, that
    passes unchanged from the command line through table, evaluate and run_trial to load_engine
    (and pickles to evaluate's worker processes)."""

    ablate: tuple[str, ...] = ()  # methods switched off: any of ABLATIONS
    first_motion: str | None = None  # start with this motion instead of the selected one
    aborts: bool = True  # False: the engine never aborts (bound studies: services/abort_bounds.py)
    motions_dir: str | None = None  # another motion set than motions/ (a variant under study)
    com_reference: str = DEFAULT_COM_REFERENCE  # the balancer's CoM_foot estimate (EngineConfig)

    def __post_init__(self) -> None:
        object.__setattr__(self, "ablate", check_ablate(self.ablate))
        if self.com_reference not in COM_REFERENCES:
            raise ValueError(f"--com-reference {self.com_reference!r}: choose from {', '.join(COM_REFERENCES)}")
        if self.motions_dir is not None:
            object.__setattr__(self, "motions_dir", str(self.motions_dir))

    def summary(self) -> dict:
        """The options a campaign's summary records (motions_dir and first_motion only when set)."""
        out: dict = {"ablate": list(self.ablate)}
        if self.motions_dir is not None:
            out["motions_dir"] = self.motions_dir
        if self.first_motion is not None:
            out["first_motion"] = self.first_motion
        out["com_reference"] = self.com_reference
        return out


def ablated(motions: dict[str, Motion], ablate: tuple[str, ...]) -> dict[str, Motion]:
    """The motions as the ablation plays them: without conditions, optional keyframes and waits
    when "conditions" is ablated (the engine's other switches are EngineConfig's)."""
    return {k: without_conditions(m) for k, m in motions.items()} if "conditions" in ablate else motions


def load_engine(options: EngineOptions = EngineOptions(), motions: dict[str, Motion] | None = None) -> GetUpEngine:
    """The engine `options` describe; `motions` (already loaded) overrides options.motions_dir."""
    if motions is None:
        motions = motion_loader.load_dir() if options.motions_dir is None else motion_loader.load_dir(options.motions_dir)
    ablate = options.ablate
    motions = ablated(motions, ablate)
    config = EngineConfig(balancer="balancer" not in ablate, compensation="compensation" not in ablate,
                          aborts=options.aborts, com_reference=options.com_reference)
    return GetUpEngine(motions, motion_loader.limits(), config, ArmGeometry.from_figures(F.figures()),
                       first_motion=options.first_motion, body=BodyModel.from_figures(F.figures()))
