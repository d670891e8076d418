"""The robot model: a chain of square modules joined by hinges at shared corners.

Conventions (see ``docs/kinematics.md``): lengths in the scenario's units
(centimetres), angles in degrees, counter-clockwise positive.  ``q[0]`` is the
absolute heading of module 1, ``q[i]`` (i >= 1) the angle of module ``i+1``
relative to module ``i``.  Each link is ``adjacent`` (the two hinges of a
module sit on neighbouring corners) or ``diagonal`` (on opposite corners).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from drina.errors import InputError

ADJACENT = "adjacent"
DIAGONAL = "diagonal"
HINGE_TYPES = (ADJACENT, DIAGONAL)
#: How far (degrees) a hinge angle may pass its joint limit and still count as inside (rounding).
JOINT_SLACK = 1e-9

#: Angle, relative to a module's link direction, at which the module's 90-degree
#: corner wedge starts at the hinge it shares with the *previous* module ...
_WEDGE_AT_OWN_HINGE = {ADJACENT: 0.0, DIAGONAL: -45.0}
#: ... and at the hinge it shares with the *next* module.
_WEDGE_AT_NEXT_HINGE = {ADJACENT: 90.0, DIAGONAL: 135.0}


def default_hinges(modules: int) -> tuple[str, ...]:
    """The documented default hinge layout for ``modules`` modules.

    Four modules use the paper's Smorphi layout ``adjacent, adjacent,
    diagonal``.  Every other count uses all-``adjacent`` links, with which the
    chain can always form a straight line (all angles zero) and folds into a
    compact polyomino (see :data:`DEFAULT_SHAPES`).
    """
    if modules < 2:
        raise InputError(f"a robot needs at least 2 modules, got {modules}", field="robot.modules")
    if modules == 4:
        return (ADJACENT, ADJACENT, DIAGONAL)
    return (ADJACENT,) * (modules - 1)


#: Named shapes of the default layouts, as full angle vectors (q1 is the
#: shape's default heading).  The four-module vectors are the paper's where they
#: are valid (``docs/kinematics.md`` lists the two that are not).
DEFAULT_SHAPES: dict[int, dict[str, tuple[float, ...]]] = {
    2: {"I": (0.0, 0.0), "V": (0.0, -90.0)},
    3: {"I": (0.0, 0.0, 0.0), "L": (0.0, -180.0, 0.0), "V": (0.0, -90.0, -90.0)},
    4: {
        "O": (90.0, 0.0, -135.0, -135.0),
        "I": (180.0, 0.0, 45.0, -135.0),
        "L": (180.0, 0.0, 45.0, 45.0),
        "Z": (180.0, -180.0, 45.0, 45.0),
        "T": (180.0, -90.0, -135.0, 45.0),
    },
    5: {
        "I": (0.0, 0.0, 0.0, 0.0, 0.0),
        "P": (0.0, -180.0, -90.0, 0.0, -180.0),
        "L": (0.0, 0.0, 0.0, 0.0, -180.0),
        "U": (0.0, -180.0, 0.0, 0.0, -180.0),
    },
}


def wrap180(angle: float) -> float:
    """Map an angle in degrees to [-180, 180)."""
    return (angle + 180.0) % 360.0 - 180.0


@dataclass(frozen=True)
class Robot:
    """A chain of ``modules`` squares of side ``side`` with the given hinge layout.

    ``joint_limits`` holds one ``(lo, hi)`` range per hinge (for q2..qn, in
    degrees).  By default each is the full range the geometry allows: the two
    squares meeting at a hinge never overlap, and they share an edge at both
    ends of the range.  A given range must lie inside the geometric one.
    ``shapes`` maps shape names to full angle vectors.
    """

    modules: int
    side: float
    hinges: tuple[str, ...] = ()
    joint_limits: tuple[tuple[float, float], ...] = ()
    shapes: Mapping[str, tuple[float, ...]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if isinstance(self.modules, bool) or not isinstance(self.modules, int) or self.modules < 2:
            raise InputError(f"must be an integer >= 2, got {self.modules!r}", field="robot.modules")
        if not _is_finite_number(self.side) or self.side <= 0:
            raise InputError(f"must be a positive number, got {self.side!r}", field="robot.side")
        hinges = tuple(self.hinges) if self.hinges else default_hinges(self.modules)
        if len(hinges) != self.modules - 1:
            raise InputError(
                f"needs {self.modules - 1} entries (one per hinge) for {self.modules} modules, got {len(hinges)}",
                field="robot.hinges",
            )
        for i, h in enumerate(hinges):
            if h not in HINGE_TYPES:
                raise InputError(f"must be 'adjacent' or 'diagonal', got {h!r}", field=f"robot.hinges[{i}]")
        object.__setattr__(self, "hinges", hinges)
        geometric = self.geometric_joint_limits()
        if self.joint_limits:
            limits = tuple((float(lo), float(hi)) for lo, hi in self.joint_limits)
            if len(limits) != self.modules - 1:
                raise InputError(
                    f"needs {self.modules - 1} [lo, hi] ranges (one per hinge), got {len(limits)}",
                    field="robot.joint_limits",
                )
            for i, ((lo, hi), (glo, ghi)) in enumerate(zip(limits, geometric, strict=True)):
                if not (_is_finite_number(lo) and _is_finite_number(hi)) or lo > hi:
                    raise InputError(f"must be [lo, hi] with lo <= hi, got {[lo, hi]}", field=f"robot.joint_limits[{i}]")
                if lo < glo - 1e-9 or hi > ghi + 1e-9:
                    raise InputError(
                        f"[{lo:g}, {hi:g}] leaves the range [{glo:g}, {ghi:g}] in which the two modules do not overlap",
                        field=f"robot.joint_limits[{i}]",
                    )
        else:
            limits = geometric
        object.__setattr__(self, "joint_limits", limits)
        shapes = {}
        if hinges == default_hinges(self.modules):  # default shapes that the joint limits allow
            for name, q in DEFAULT_SHAPES.get(self.modules, {}).items():
                try:
                    shapes[name] = self.check_angles(q)
                except InputError:
                    pass
        for name, q in dict(self.shapes).items():
            shapes[str(name)] = self.check_angles(tuple(float(v) for v in q), field=f"robot.shapes.{name}")
        object.__setattr__(self, "shapes", shapes)

    # -- geometry ----------------------------------------------------------
    def link_lengths(self) -> tuple[float, ...]:
        """Distance from each module's first hinge to its second (n-1 values)."""
        return tuple(self.side * (math.sqrt(2.0) if h == DIAGONAL else 1.0) for h in self.hinges)

    def module_kinds(self) -> tuple[str, ...]:
        """How each module's square sits on its link (the last module is 'adjacent')."""
        return self.hinges + (ADJACENT,)

    def geometric_joint_limits(self) -> tuple[tuple[float, float], ...]:
        """The range of each q_i (i >= 2) in which modules i-1 and i do not overlap.

        Both squares have the hinge as a corner, so each lies in its own
        90-degree wedge at that corner: they overlap exactly when the wedges
        do.  The wedges are disjoint for a closed 180-degree range of q_i.
        """
        kinds = self.module_kinds()
        limits = []
        for i in range(1, self.modules):
            a = _WEDGE_AT_NEXT_HINGE[kinds[i - 1]]
            b = _WEDGE_AT_OWN_HINGE[kinds[i]]
            lo = wrap180(a - b + 90.0)
            limits.append((lo, lo + 180.0))
        return tuple(limits)

    # -- angles ------------------------------------------------------------
    def normalise(self, q: Sequence[float]) -> tuple[float, ...]:
        """Canonical angles: q1 in [-180, 180), q_i (i >= 2) inside its joint range mod 360.

        Angles outside their range (after any multiple of 360) are returned
        unchanged so that :meth:`check_angles` can report them.
        """
        out = [wrap180(float(q[0]))]
        for v, (lo, hi) in zip(q[1:], self.joint_limits, strict=True):
            v = float(v)
            k = lo + ((v - lo) % 360.0)
            if k > hi + 1e-9 and abs(k - 360.0 - lo) < 1e-9:
                k -= 360.0
            out.append(k if k <= hi + 1e-9 else v)
        return tuple(out)

    def check_angles(self, q: Sequence[float], *, field: str = "q") -> tuple[float, ...]:
        """Validate an angle vector and return its canonical form, or raise InputError."""
        if isinstance(q, (str, bytes)) or not isinstance(q, Sequence):
            raise InputError(f"must be a list of {self.modules} angles", field=field)
        if len(q) != self.modules:
            raise InputError(f"needs {self.modules} angles (one per module), got {len(q)}", field=field)
        for i, v in enumerate(q):
            if not _is_finite_number(v):
                raise InputError(f"angle {i + 1} must be a finite number, got {v!r}", field=field)
        norm = self.normalise(q)
        for i, (v, (lo, hi)) in enumerate(zip(norm[1:], self.joint_limits, strict=True)):
            if not (lo - JOINT_SLACK <= v <= hi + JOINT_SLACK):
                raise InputError(
                    f"q{i + 2} = {float(q[i + 1]):g} is outside its joint range [{lo:g}, {hi:g}]",
                    field=field,
                )
        return norm

    def shape(self, name: str, heading: float | None = None) -> tuple[float, ...]:
        """The angle vector of a named shape, optionally with another heading (q1)."""
        if name not in self.shapes:
            # shape names are letters people type either way: 'o' is the O
            folded = {k.casefold(): k for k in self.shapes}
            if isinstance(name, str) and name.casefold() in folded:
                name = folded[name.casefold()]
            else:
                known = ", ".join(sorted(self.shapes)) or "none"
                raise InputError(f"unknown shape {name!r} (this robot knows: {known})", field="shape")
        q = list(self.shapes[name])
        if heading is not None:
            q[0] = float(heading)
        return self.normalise(q)

    def describe(self) -> dict:
        """The robot as written in a plan file."""
        return {"modules": self.modules, "side": self.side, "hinges": list(self.hinges)}


def _is_finite_number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
