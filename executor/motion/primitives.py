"""Run a unit's primitive: dispatch on its family (:mod:`executor.motion.families`) to the transfer,
tool and appliance primitives, and combine their checks.

Every primitive returns a :class:`~executor.motion.checks.PrimitiveCheck` measured from the simulation
(the landed share of a pour, the strokes through a cut object, the mean displacement of mixed contents,
a knob's angle, a temperature). A ``symbolic`` unit runs nothing and says why.

``aim`` is the label the motion is directed at instead of its target (a deliberately wrong target for
tests); the check still judges the real roles.
"""

from __future__ import annotations

from executor.motion import appliance, tooling, transfer
from executor.motion.checks import PrimitiveCheck, fail
from executor.motion.driver import Driver
from executor.motion.families import CARRY, CUT, HEAT, MIX, POUR, SWITCH, SYMBOLIC, WHOLE_CUTS, Roles
from executor.scene.appear import appear
from executor.scene.kinds import APPLIANCE, CONTAINER, PARTICLE, UTENSIL
from executor.scene.model import SceneObject


def run_primitive(drv: Driver, roles: Roles, *, aim: str | None = None) -> PrimitiveCheck:
    """Execute the primitive of ``roles.family`` and return its physical check."""
    if roles.family == SYMBOLIC:
        return PrimitiveCheck(True, f"symbolic: {roles.note}", symbolic=True)
    sc = drv.scene
    for lab in {roles.subject, roles.tool, roles.source, roles.target, *(m[0] for m in roles.moves)}:
        if lab is not None and lab not in sc.present:
            appear(sc, lab)  # present in the world but not yet in the scene: it appears at its spot
    try:
        return _FAMILIES[roles.family](drv, roles, aim)
    finally:
        drv.release()


def _obj(drv: Driver, label: str | None) -> SceneObject | None:
    return drv.scene.obj(label)


def _combine(checks: list[PrimitiveCheck]) -> PrimitiveCheck:
    if len(checks) == 1:
        return checks[0]
    bad = [c for c in checks if not c.ok]
    first = bad[0] if bad else checks[0]
    why = "; ".join(c.why for c in checks)
    return PrimitiveCheck(not bad, why, first.value, first.threshold, first.measure)


def _transfer(
    drv: Driver,
    move: tuple[str, str | None, str | None],
    aim: str | None,
    carry: bool,
    keep: frozenset[str] = frozenset(),
) -> PrimitiveCheck:
    subj, src, dst = (_obj(drv, lab) for lab in move)
    assert subj is not None
    aimed = _obj(drv, aim) if aim is not None else dst
    liquid = subj.body < 0 or subj.kind == PARTICLE
    if dst is not None and dst.kind == UTENSIL:  # scooped up, loaded on a brush: the tool dips in
        return tooling.dip(drv, dst, subj, src)
    if dst is None:
        if subj.in_pieces:
            return _combine([transfer.carry_one(drv, part, None, None) for part in subj.piece_parts])
        if liquid:
            return fail(f"{subj.label} has nowhere to go", "landed share")
        return transfer.carry_one(drv, subj, None, aimed)
    assert aimed is not None
    if carry and subj.in_pieces:
        return transfer.carry_pieces(drv, subj, dst, aimed)
    if carry and not liquid:
        return transfer.carry_one(drv, subj, dst, aimed, keep)
    if dst.kind == APPLIANCE and subj.kind == CONTAINER and subj.free:
        # an appliance holds no particles (layout.can_hold): a vessel a pour-family unit moves onto the
        # stove is set there (official EPIC-P01_01 FU 22 tipped a cooking pan's contents onto the stove)
        return transfer.carry_one(drv, subj, dst, aimed, keep)
    return transfer.pour(drv, subj, src, dst, aimed)


def _carry(drv: Driver, roles: Roles, aim: str | None) -> PrimitiveCheck:
    keep = frozenset(lab for m in roles.moves for lab in m if lab is not None)
    return _combine([_transfer(drv, m, aim, True, keep | {roles.tool or ""}) for m in roles.moves])


def _pour(drv: Driver, roles: Roles, aim: str | None) -> PrimitiveCheck:
    """Each move in turn; moves of one vessel's powders or liquids into one target are one pour
    (:func:`executor.motion.transfer.pour_together`: the salt and pepper of a bowl, sprinkled on a
    chop, leave it in the one tipping)."""
    checks: list[PrimitiveCheck] = []
    moves = list(roles.moves)
    while moves:
        first = moves.pop(0)
        group = [m for m in moves if m[1:] == first[1:] and _together(drv, first, m)]
        if not group:
            checks.append(_transfer(drv, first, aim, carry=False))
            continue
        moves = [m for m in moves if m not in group]
        src, dst = _obj(drv, first[1]), _obj(drv, first[2])
        matters = [so for m in (first, *group) if (so := _obj(drv, m[0])) is not None]
        assert src is not None and dst is not None
        aimed = (_obj(drv, aim) if aim is not None else None) or dst
        checks += transfer.pour_together(drv, matters, src, dst, aimed)
    return _combine(checks)


def _together(
    drv: Driver, a: tuple[str, str | None, str | None], b: tuple[str, str | None, str | None]
) -> bool:
    """Moves ``a`` and ``b`` pour particles of one vessel (a container, not the target) into one
    target that is no utensil."""
    src, dst = _obj(drv, a[1]), _obj(drv, a[2])
    if src is None or dst is None or src is dst or src.kind != CONTAINER or dst.kind in (UTENSIL, APPLIANCE):
        return False
    subjects = [_obj(drv, a[0]), _obj(drv, b[0])]
    return all(
        s is not None and s.particles and not s.in_pieces and (s.body < 0 or s.kind == PARTICLE)
        for s in subjects
    )


def _cut(drv: Driver, roles: Roles, aim: str | None) -> PrimitiveCheck:
    subj = _obj(drv, roles.subject)
    assert subj is not None
    aimed = _obj(drv, aim) or subj
    check = tooling.cut(drv, subj, _obj(drv, roles.tool), aimed, pieces=roles.motion not in WHOLE_CUTS)
    if not check.ok or not roles.moves:
        return check
    # left whole and put elsewhere: the cracked egg goes into the bowl
    return _combine([check, *(_transfer(drv, m, None, carry=True) for m in roles.moves)])


def _mix(drv: Driver, roles: Roles, aim: str | None) -> PrimitiveCheck:
    vessel = _obj(drv, roles.target)
    assert vessel is not None
    aimed, tool = _obj(drv, aim) or vessel, _obj(drv, roles.tool)
    # a lid on the vessel (or one fallen in onto the food) is in the way of what is added and of the
    # stirring tool: it is taken off to the table first (official 0021: the finger pressed the blender
    # cup's lid down and drove the cup through the table), and put back after
    covers = tooling.covers(drv, vessel, tool)
    checks = [transfer.carry_one(drv, so, None, None) for so in covers]
    if all(c.ok for c in checks):  # then the ingredients from elsewhere
        checks += [_transfer(drv, m, None, carry=False) for m in roles.pre]
    if any(not c.ok for c in checks):
        return _combine(checks)
    stirred = tooling.mix(drv, vessel, tool, aimed)
    # a lid as wide as the vessel is put back on its rim; a narrower one stays on the table: put back
    # onto the full blender jar it fell in on the heap and drove the jar through the table (ACT-0080)
    vx, vy = vessel.spec.size[:2]
    wide = [so for so in covers if so.spec.size[0] >= vx and so.spec.size[1] >= vy]
    put = [transfer.carry_one(drv, so, vessel, vessel) for so in wide] if stirred.ok else []
    return _combine([*checks, stirred, *put])


def _switch(drv: Driver, roles: Roles, aim: str | None) -> PrimitiveCheck:
    app = _obj(drv, roles.target)
    assert app is not None
    aimed = _obj(drv, aim) or app
    return appliance.switch(drv, app, roles.switch_on, aimed)


def _heat(drv: Driver, roles: Roles, aim: str | None) -> PrimitiveCheck:
    subj, app = _obj(drv, roles.subject), _obj(drv, roles.target)
    assert subj is not None and app is not None
    aimed = _obj(drv, aim) or app
    if roles.turn_on and not appliance.is_on(drv, app):  # the unit switches its appliance on first
        on = appliance.switch(drv, app, True, aimed)
        if not on.ok:
            return on
        h = appliance.heat(drv, subj, app, roles.motion, aimed)
        return PrimitiveCheck(h.ok, f"{on.why}; {h.why}", h.value, h.threshold, h.measure)
    return appliance.heat(drv, subj, app, roles.motion, aimed)


_FAMILIES = {CARRY: _carry, POUR: _pour, CUT: _cut, MIX: _mix, SWITCH: _switch, HEAT: _heat}
