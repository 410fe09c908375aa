"""What a primitive returns: :class:`PrimitiveCheck`, the measured effect against its threshold, with a
reason a person can read ("41% of the particles spilled", "knife passed 3 cm beside the tomato")."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PrimitiveCheck:
    """Outcome of a primitive's physical check: ``value`` (the ``measure``) compared with ``threshold``."""

    ok: bool
    why: str
    value: float = 0.0
    threshold: float = 0.0
    measure: str = ""
    symbolic: bool = False


def fail(why: str, measure: str = "") -> PrimitiveCheck:
    return PrimitiveCheck(False, why, 0.0, 0.0, measure)
