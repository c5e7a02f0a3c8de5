"""Read motion files (YAML) and hand them to the core's validator.

`load_dir` / `load_files` return a complete, cross-checked motion set or raise MotionError with
file, motion, keyframe and field. A motion may `include` another's keyframes; the includes are
resolved over the whole set before any motion is parsed (getup_core.keyframes.resolve_includes). `MotionLibrary` keeps the last good set: a reload that fails
leaves it untouched, so a bad edit never replaces working motions on a running controller.
"""
from __future__ import annotations

from pathlib import Path

import yaml

from getup_core.keyframes import Motion, MotionError, check_references, json_schema, parse_motion, resolve_includes
from getup_core.limits import JointLimits

from . import figures as F

MOTIONS_DIR = F.ROOT / "motions"


def limits() -> JointLimits:
    return JointLimits.from_figures(F.figures())


def load_files(paths: list[Path | str], joint_limits: JointLimits | None = None) -> dict[str, Motion]:
    """Read, resolve includes (across the whole set), validate and cross-check the motion files."""
    joint_limits = joint_limits or limits()
    docs: dict[str, object] = {}
    sources: dict[str, str] = {}
    for path in paths:
        path = Path(path)
        name = path.name
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as e:
            raise MotionError(f"{name}: cannot read: {e.strerror}") from None
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            where = f" line {mark.line + 1}" if mark else ""
            raise MotionError(f"{name}:{where}: not valid YAML") from None
        key = data.get("name") if isinstance(data, dict) and isinstance(data.get("name"), str) else None
        if key is None:
            parse_motion(data, source=name, limits=joint_limits)  # raises the error that names what is wrong
        if key in docs:
            raise MotionError(f"{name}: motion {key}: motion.name: also defined in {sources[key]}")
        docs[key] = data
        sources[key] = name
    resolved = resolve_includes(docs, sources)
    motions = {key: parse_motion(d, source=sources[key], limits=joint_limits) for key, d in resolved.items()}
    check_references(motions, sources)
    return motions


def load_dir(directory: Path | str = MOTIONS_DIR) -> dict[str, Motion]:
    files = sorted(Path(directory).glob("*.yaml"))
    if not files:
        raise MotionError(f"{directory}: no motion files (*.yaml)")
    return load_files(files)


class MotionLibrary:
    """The controller's motion set, reloadable without ever losing a good set."""

    def __init__(self, directory: Path | str = MOTIONS_DIR) -> None:
        self.directory = Path(directory)
        self.motions = load_dir(self.directory)
        self.rejected = 0
        self.last_error: str | None = None

    def reload(self) -> bool:
        try:
            new = load_dir(self.directory)
        except MotionError as e:
            self.rejected += 1
            self.last_error = str(e)
            return False
        self.motions = new
        self.last_error = None
        return True


def schema() -> dict:
    return json_schema()
