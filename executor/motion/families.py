"""The one table of motions: every motion of the course and official data sets → its family, and the
rules that fill its roles (subject, tool, source, target) from a unit.

Families and what they do physically:

* ``carry`` — pick the subject up and put it down in/on the target (the table when there is none);
* ``pour`` — move matter from a source vessel into a target: particles for liquids and powders, the
  body itself for a solid (the source is tipped over the target); with a tool (scrape, spread) the
  tool sweeps through the source first;
* ``cut`` — a blade (the tool, else the gripper's finger) strokes through the subject, which becomes
  pieces; one a cut leaves whole and puts elsewhere (an egg cracked ``in [bowl]``) is carried there;
* ``mix`` — a tool (else the gripper's finger) stirs the contents of the target vessel; ingredients
  mixed in from another container are first transferred into it;
* ``switch`` — the gripper's finger pushes an appliance's knob lever round its hinge (on or off);
* ``heat`` — the target (a vessel, or a piece) stands on a switched-on appliance while a documented
  heating model integrates its temperature (:mod:`executor.motion.appliance`);
* ``symbolic`` — a unit with no physical effect this simulation models (open, wait, wash, shape…): it
  runs no primitive, says so, and is recorded as symbolic.

Roles come from what the unit changes, not from input order:

* an input whose output is in or on something else (``in [X]``, ``on [X]``) *moves* to ``X`` (``None``:
  the table);
* an input vessel whose output has more ingredients *receives* them (the target), and each new
  ingredient with a body is a moved subject, whose source is the vessel it is in (an ingredient is
  gained in any list state: ``contains {…}``, ``greased {oil}``, ``salted {salt}``); a relocation to a
  holder that has no body (a misspelt ``in [ribs]``, ``in [muff]``, ``on [meat]``) or that the unit does
  not take (``in [pan]`` where its vessel is the ``cooking pan``) goes to the input that gains the label;
* a liquid or powder put ``on [X]``, a food the unit takes (``olive oil (on [shrimp])``), is poured
  onto it;
* the tool is the first utensil input that is not itself moved.
* a mix-family unit that only moves matter out of a vessel onto a food or a sheet that gains it, while
  no deep vessel gains anything (``grind`` black pepper onto the shrimp, salt onto the beans on a
  foil), is executed as a pour.
* a ``fold`` of a food over the filling it holds (a tortilla, a dumpling wrapper), into which nothing
  is mixed, changes its shape: symbolic.

A motion absent from :data:`MOTIONS` is matched by the first word of its name (``"chop finely"`` →
``chop``), else it is ``symbolic``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from executor.scene.kinds import APPLIANCE, CONTAINER, FIXTURE, PARTICLE, UTENSIL
from executor.scene.model import Scene
from foon.model import FoonObject, FunctionalUnit, motion_base

CARRY, POUR, CUT, MIX, SWITCH, HEAT, SYMBOLIC = "carry", "pour", "cut", "mix", "switch", "heat", "symbolic"
FAMILIES = (CARRY, POUR, CUT, MIX, SWITCH, HEAT, SYMBOLIC)
PHYSICAL = (CARRY, POUR, CUT, MIX, SWITCH, HEAT)


def _fam(family: str, names: str) -> dict[str, str]:
    return {n.strip(): family for n in names.split("|") if n.strip()}


#: motion base name → family: every motion of the course motion table, of both data sets' units and of
#: the bundled example (a test checks it), plus common synonyms.
MOTIONS: dict[str, str] = {
    **_fam(
        CARRY,
        "pick-and-place|place|add|insert|put inside|remove|take out|throw away|cover|uncover|attach|detach|"
        "wrap|unwrap|tuck ends|tear and place|tear and cover|scoop and place|flip and place|flip and stack|"
        "place and spread|dip|chill|freeze|defrost|flip|move|put|transfer|pick up|scoop|rim",
    ),
    **_fam(
        POUR,
        "pour|pour and blend|pour and mix|pour and stir|pour and spread|pour and scrape|pour and strain|"
        "scoop and pour|mix and pour|scrape and pour|grind and pour|sprinkle|grind and sprinkle|drain|fill|"
        "drip|spray|sift|coat|squeeze|squeeze and scrape|scrape|spread|scoop and spread|cook and spread|"
        "brush|skim|stir and strain",
    ),
    **_fam(
        CUT,
        "chop|cut|slice|dice|mince|cut open|cut with slits|cut off ends|cut off skin|cut in half|make slits|"
        "peel|core|grate|shave|tear|tear apart|rip open|break|break apart|crack|divide|take apart|pull apart|"
        "poke|julienne|cube",
    ),
    **_fam(
        MIX,
        "mix|stir|whisk|blend|beat|fold|combine|cook and stir|stir and melt|stir and fry|mix and mash|mash|"
        "knead|shake|cook and shake|grind|rub",
    ),
    **_fam(SWITCH, "turn on|turn off|preheat|light|switch on|switch off"),
    **_fam(
        HEAT,
        "fry|cook|simmer|bake|boil|heat|broil|toast|melt|brew|press and cook|fry and flip|cook and flip",
    ),
    **_fam(
        SYMBOLIC,
        "measure|rinse|wash|wipe|open|close|roll|shape|roll and shape|fold and pinch|press|sit|ferment|soak|"
        "cool down|hold|wait",
    ),
}

#: why a symbolic motion runs no primitive (shown in the FU's note)
SYMBOLIC_WHY = "no physical effect this simulation models"

_TOOLED_POURS = frozenset(
    [
        "scrape",
        "pour and scrape",
        "scrape and pour",
        "spread",
        "scoop and spread",
        "cook and spread",
        "brush",
        "skim",
        "squeeze and scrape",
        "scoop and pour",
        "pour and spread",
    ]
)
_OFF_WORDS = frozenset(("off",))
#: cut motions that leave the object whole (peeled, cored, cracked open…): no pieces
WHOLE_CUTS = frozenset(
    [
        "peel",
        "core",
        "crack",
        "poke",
        "cut open",
        "cut with slits",
        "cut off ends",
        "cut off skin",
        "make slits",
        "rip open",
        "shave",
    ]
)


def family_of(motion: str) -> str:
    """The family of a motion name (``*`` and case ignored; first word; else symbolic)."""
    base = motion_base(motion)
    if base in MOTIONS:
        return MOTIONS[base]
    head = base.split(" ")[0] if base else ""
    return MOTIONS.get(head, SYMBOLIC)


@dataclass(frozen=True)
class Roles:
    """Who does what in a unit. ``family`` is the family executed (``symbolic`` when the roles cannot
    be filled, with the reason in ``note``); ``moves`` lists every (subject, source, target) transfer
    the unit makes, in order (the first is ``subject``/``source``/``target``); ``pre`` the transfers a
    mix must make first (an ingredient mixed in from another container)."""

    family: str
    subject: str | None = None
    tool: str | None = None
    source: str | None = None
    target: str | None = None
    moves: tuple[tuple[str, str | None, str | None], ...] = ()
    pre: tuple[tuple[str, str | None, str | None], ...] = ()
    note: str = ""
    switch_on: bool = True
    motion: str = ""
    turn_on: bool = False  # heat: the unit takes its appliance off and gives it back on (it switches it)

    @property
    def symbolic(self) -> bool:
        return self.family == SYMBOLIC

    @property
    def materials(self) -> tuple[str, ...]:
        return tuple(m[0] for m in self.moves)


def _by_label(objs: Iterable[FoonObject]) -> dict[str, FoonObject]:
    out: dict[str, FoonObject] = {}
    for o in objs:
        out.setdefault(o.label, o)
    return out


def place(o: FoonObject) -> str | None:
    """Where ``o`` is: its container (``in [bowl]``), else what it lies on (``on [cutting board]``)."""
    if o.container is not None:
        return o.container
    return next((s.args[0] for s in o.states if s.name == "on" and s.bracket == "[" and s.args), None)


#: states that say where an object is, not what it holds, even when written with a list's braces
_PLACE_STATES = frozenset(("on", "in"))


def held_labels(o: FoonObject) -> set[str]:
    """Every label ``o`` names in a list: ``contains {a,b}``, and ``greased {oil}``, ``salted {salt}``;
    not where it is: the filling put ``on {dough}`` holds no dough (official 0086 apple turnover: read
    as gained, the dough was carried onto its own filling, which fell off it)."""
    return {a for s in o.states if s.bracket == "{" and s.name not in _PLACE_STATES for a in s.args}


def changes(unit: FunctionalUnit) -> tuple[list[tuple[str, str | None, str | None]], dict[str, set[str]]]:
    """What ``unit`` changes: the relocations ``(label, from, to)`` of inputs whose output is in or on
    something else (:func:`place`), and per input label the ingredients its output gains (any list
    state: ``contains {…}``, ``greased {…}``)."""
    ins, outs = _by_label(unit.inputs), _by_label(unit.outputs)
    moved = [
        (lab, place(o), place(outs[lab]))
        for lab, o in ins.items()
        if lab in outs and place(outs[lab]) != place(o)
    ]
    gains = {
        lab: held_labels(outs[lab]) - held_labels(o) - {lab}
        for lab, o in ins.items()
        if lab in outs and held_labels(outs[lab]) - held_labels(o) - {lab}
    }
    return moved, gains


@dataclass
class _Ctx:
    """What every family's role rule reads of one unit in one scene."""

    unit: FunctionalUnit
    scene: Scene
    name: str  # the motion's base name
    labels: list[str]  # input labels with a body, in the unit's order
    kind: dict[str, str]
    ins: dict[str, FoonObject]
    moves: list[tuple[str, str | None, str | None]]
    gains: dict[str, set[str]]
    tool: str | None
    appliance: str | None

    @property
    def objs(self) -> dict[str, Any]:
        return self.scene.objects

    def sym(self, why: str) -> Roles:
        return Roles(SYMBOLIC, note=why, motion=self.name)


_HOLDERS = (CONTAINER, FIXTURE, APPLIANCE)


def resolve_roles(unit: FunctionalUnit, scene: Scene, family: str | None = None) -> Roles:
    """The roles of ``unit`` in ``scene`` (see the module docstring). Labels without a body are ignored."""
    fam = family or family_of(unit.motion.name)
    name = motion_base(unit.motion.name)
    if fam == SYMBOLIC:
        return Roles(SYMBOLIC, note=f"{name!r}: {SYMBOLIC_WHY}", motion=name)
    ctx = _context(unit, scene, name)
    rule = _ROLE_RULES.get(fam)
    return rule(ctx, fam) if rule is not None else ctx.sym(f"{name!r}: {SYMBOLIC_WHY}")


def _context(unit: FunctionalUnit, scene: Scene, name: str) -> _Ctx:
    objs = scene.objects
    labels = list(dict.fromkeys(o.label for o in unit.inputs if o.label in objs))
    kind = {lab: objs[lab].kind for lab in labels}
    ins = _by_label(unit.inputs)
    moved, gains = changes(unit)
    moves = _relocations(moved, gains, objs, kind, ins)
    moves += _ingredient_moves(gains, objs, ins, {m[0] for m in moves})
    moving = {m[0] for m in moves}
    tool = next((lab for lab in labels if kind[lab] == UTENSIL and lab not in moving), None)
    appliance = next((lab for lab in labels if kind[lab] == APPLIANCE), None)
    return _Ctx(unit, scene, name, labels, kind, ins, moves, gains, tool, appliance)


def _relocations(
    moved: list[tuple[str, str | None, str | None]],
    gains: dict[str, set[str]],
    objs: dict[str, Any],
    kind: dict[str, str],
    ins: dict[str, FoonObject],
) -> list[tuple[str, str | None, str | None]]:
    """The unit's relocations as scene moves ``(label, source, destination)``."""
    # who gains each label as an ingredient (``salt (in [ribs])`` with ``rib (contains {salt})``: the
    # output names no holder in the scene, the rib that gains it is where it goes)
    # (a utensil that gains it is loaded with it: ``olive oil (on {brush})`` with ``brush (contains
    # {olive oil})``, official 0085, is a dip of the brush)
    gainer = {
        lab: tgt
        for tgt, new in reversed(list(gains.items()))  # the first gainer wins
        for lab in new
        if tgt in objs and objs[tgt].kind in (*_HOLDERS, UTENSIL, "ingredient")
    }
    moves = []
    for lab, src, dst in moved:
        if lab not in objs or kind[lab] in (APPLIANCE, FIXTURE):
            continue
        # a food of the unit is a holder too: ``white rice (on [seaweed])``, the seaweed sheet an input
        # (official 0067 onigiri: "white rice has nowhere to go"); olive oil put ``on [shrimp]`` (0014)
        kinds = (*_HOLDERS, UTENSIL, "ingredient") if dst in ins else (*_HOLDERS, UTENSIL)
        dst_ok = dst if dst in objs and objs[dst].kind in kinds and dst != lab else None
        if dst_ok is not None and objs[dst_ok].kind == "ingredient" and _vessel(gainer.get(lab), objs):
            # ... unless a vessel gains it: diced potato ``on [salad dressing]`` goes into the bowl that
            # holds the dressing and now contains the potato (official 0009 potato salad FU 67)
            dst_ok = gainer[lab]
        # a holder the unit does not take (``in [pan]`` where its vessel is the cooking pan, ``in [muff]``,
        # ``on [meat]``), or none with a body: the input that gains the label is where it goes
        if (dst_ok is None or dst_ok not in ins) and gainer.get(lab, lab) != lab:
            dst_ok = gainer[lab]
        if dst_ok is None and dst is not None and dst not in objs:
            dst_ok = _named_by_head(dst, lab, ins)
        src_ok = src if src in objs and src != lab else None
        moves.append((lab, src_ok, dst_ok))
    return moves


def _vessel(gainer: str | None, objs: dict[str, Any]) -> bool:
    return gainer is not None and gainer in objs and objs[gainer].kind in _HOLDERS


def _named_by_head(name: str, moved: str, ins: dict[str, FoonObject]) -> str | None:
    """The one input of the unit (not ``moved``) whose label ends in the word(s) ``name``, the head of
    its name: ``paprika (on [kofta])`` sprinkled on the ``lentil kofta`` (official ACT-0054 lentil
    kofta: "no object of the scene is 'kofta'"). None when no input, or more than one, is so named."""
    found = [lab for lab in ins if lab != moved and re.sub(r" #\d+$", "", lab).endswith(" " + name)]
    return found[0] if len(found) == 1 else None


def _ingredient_moves(
    gains: dict[str, set[str]], objs: dict[str, Any], ins: dict[str, FoonObject], moving: set[str]
) -> list[tuple[str, str | None, str | None]]:
    """Ingredients a holder gains that no relocation moves already: into the holder that gains them."""
    moves = []
    for tgt, new in gains.items():
        if tgt not in objs or objs[tgt].kind not in (*_HOLDERS, "ingredient"):
            continue
        for lab in sorted(new):
            if lab in objs and lab in ins and lab not in moving and lab != tgt:
                src = place(ins[lab]) if place(ins[lab]) in objs else None
                moves.append((lab, src if src != tgt else None, tgt))
                moving.add(lab)
    return moves


def _transfer_roles(c: _Ctx, fam: str) -> Roles:
    moves = [m for m in c.moves if m[0] != c.tool or fam == CARRY]
    if not moves:
        return c.sym(f"{c.name!r}: nothing in the scene changes place")
    subj, src, dst = moves[0]
    if fam == CARRY and all(c.objs[m[0]].kind == PARTICLE for m in moves):
        fam = POUR  # you cannot pick up milk: it is poured
    if fam == POUR and src is None and c.objs[subj].kind == CONTAINER:
        # pouring a vessel's contents: the vessel is the source, its contents the matter
        src = subj
    if fam == CARRY and dst is not None and c.objs[dst].kind == APPLIANCE and c.name in ("detach", "remove"):
        return c.sym(f"{c.name!r} would move {subj!r} into {dst!r}")
    t = c.tool if (fam == POUR and c.name in _TOOLED_POURS) else None
    return Roles(fam, subj, t, src, dst, tuple(moves), note=_note(fam, family_of(c.name)), motion=c.name)


def _cut_roles(c: _Ctx, fam: str) -> Roles:
    subj = next(
        (lab for lab in c.labels if c.kind[lab] not in (CONTAINER, APPLIANCE, FIXTURE, UTENSIL)),
        None,
    )
    if subj is None:
        return c.sym(f"{c.name!r}: nothing to cut")
    board = c.ins[subj].container if c.ins[subj].container in c.objs else None
    # a cut that leaves the object whole and puts it elsewhere: an egg cracked into the bowl (official
    # 0078: the egg stayed on the table, and the beat found the bowl empty, "bowl holds nothing to mix")
    into = tuple(m for m in c.moves if m[0] == subj and m[2] is not None and m[2] != subj)
    moves = into[:1] if c.name in WHOLE_CUTS else ()
    return Roles(CUT, subj, c.tool, board, board, moves=moves, motion=c.name)


def _mix_vessel(c: _Ctx) -> str | None:
    """The vessel a mix stirs: one that gains ingredients, else where moved ones go, else one with
    contents (the input vessel may be named otherwise)."""
    vessel = next((lab for lab in c.gains if lab in c.objs and c.objs[lab].kind == CONTAINER), None)
    if vessel is None:
        vessel = next((m[2] for m in c.moves if m[2] in c.objs and c.objs[m[2]].kind == CONTAINER), None)
    if vessel is None:
        vessel = next(
            (
                lab
                for lab in c.labels
                if c.kind[lab] == CONTAINER and (c.ins[lab].ingredients or _holds(c.scene, lab))
            ),
            None,
        )
    return vessel


def _mix_roles(c: _Ctx, fam: str) -> Roles:
    if _onto_food(c):
        return _transfer_roles(c, POUR)
    food = _folded_over(c)
    if food is not None:
        return c.sym(f"{c.name!r}: {food} is folded over what it holds, a shape change ({SYMBOLIC_WHY})")
    vessel = _mix_vessel(c)
    if vessel is None:
        return c.sym(f"{c.name!r}: no vessel with contents to mix")
    pre = tuple(m for m in c.moves if m[2] == vessel and m[1] != vessel)
    return Roles(MIX, vessel, c.tool, vessel, vessel, pre=pre, motion=c.name)


def _onto_food(c: _Ctx) -> bool:
    """A mix-family unit that only moves matter out of a vessel onto a food elsewhere, which gains it,
    and that no vessel gains anything in: ``grind`` black pepper from a grinder onto the shrimp (course
    shrimp mango salad FU 85) is poured, not a stir of the plate under the shrimp. Chocolate chips
    mixed into the flour of the bowl they lie in (chocolate chip muffin FU 6), and salmon put into
    the bowl of oil and pepper it is mixed with (salmon FU 39), stay a mix."""
    if any(lab in c.objs and _deep(c.objs[lab]) for lab in c.gains):
        return False
    return any(
        c.objs[lab].kind == PARTICLE
        and src is not None
        and c.objs[src].kind == CONTAINER
        and dst is not None
        and (c.objs[dst].kind not in (*_HOLDERS, UTENSIL) or c.objs[dst].spec.flat)
        and src not in _places(c, dst)  # chips tossed in the flour's bowl, salmon put in the oil's: a mix
        for lab, src, dst in c.moves
    )


def _deep(so: Any) -> bool:
    """A vessel that holds what is mixed in it: a container that is not a sheet (salt ground from a
    shaker onto the green beans on a foil, official 0047, is poured: a finger stirring the foil
    pushed the beans about it, 1.0 cm)."""
    return bool(so.kind == CONTAINER and not so.spec.flat)


def _folded_over(c: _Ctx) -> str | None:
    """The food a ``fold`` folds over the filling it holds (a tortilla over its cheese and chicken, a
    dumpling wrapper over its filling: a flat vessel in the scene), when nothing is mixed into
    anything: a change of shape, not a stir (a finger stirring official 0070's wrapper pushed the
    filling off it; 0028's plate under the tortilla held nothing to stir). Chocolate chips folded into
    the batter (the batter gains them) stay a mix."""
    if not c.name.startswith("fold") or c.gains:
        return None
    holding = [lab for lab in c.labels if c.kind[lab] not in (APPLIANCE, FIXTURE, UTENSIL, PARTICLE)]
    holding = [lab for lab in holding if held_labels(c.ins[lab])]
    foods = [lab for lab in holding if c.kind[lab] != CONTAINER]
    # a sheet of food the scene holds things on, as a flat vessel (a dumpling wrapper)
    sheets = [lab for lab in holding if c.kind[lab] == CONTAINER and c.objs[lab].spec.flat]
    return next(iter(foods + sheets), None)


def _places(c: _Ctx, label: str) -> set[str | None]:
    """Where ``label`` is before and after the unit."""
    outs = _by_label(c.unit.outputs)
    return {place(o) for o in (c.ins.get(label), outs.get(label)) if o is not None}


def _switch_roles(c: _Ctx, fam: str) -> Roles:
    if c.appliance is None:
        return c.sym(f"{c.name!r}: no appliance with a knob")
    out = _by_label(c.unit.outputs).get(c.appliance)
    on = not (_OFF_WORDS & set(c.name.split()))
    if out is not None and ("off" in out.plain_states or "on" in out.plain_states):
        on = "on" in out.plain_states
    return Roles(SWITCH, c.appliance, None, None, c.appliance, switch_on=on, motion=c.name)


def _heat_roles(c: _Ctx, fam: str) -> Roles:
    subj = next((lab for lab in c.labels if c.kind[lab] == CONTAINER), None) or next(
        (lab for lab in c.labels if c.kind[lab] not in (APPLIANCE, FIXTURE, UTENSIL, PARTICLE)), None
    )
    appliance = c.appliance
    if appliance is None and subj is not None:
        appliance = _standing_on(c.scene, subj)
    if appliance is None:
        return c.sym(f"{c.name!r}: no heat source (appliance) in the unit")
    if subj is None:
        return c.sym(f"{c.name!r}: nothing to heat")
    # ``heat`` with ``stove (off)`` in and ``stove (on)`` out switches the stove on itself (official
    # 0061 club sandwich, whose plan has no other switch: "the plan never switches it on")
    was, out = c.ins.get(appliance), _by_label(c.unit.outputs).get(appliance)
    turn_on = was is not None and "off" in was.plain_states and out is not None and "on" in out.plain_states
    return Roles(HEAT, subj, c.tool, None, appliance, motion=c.name, turn_on=turn_on)


# the role rule of each family (symbolic units need none)
_ROLE_RULES: dict[str, Callable[[_Ctx, str], Roles]] = {
    CARRY: _transfer_roles,
    POUR: _transfer_roles,
    CUT: _cut_roles,
    MIX: _mix_roles,
    SWITCH: _switch_roles,
    HEAT: _heat_roles,
}


def _standing_on(scene: Scene, label: str) -> str | None:
    """The appliance ``label`` stands on now (its centre over the appliance's top), if any."""
    so = scene.objects[label]
    if so.body < 0:
        return None
    p = scene.data.xpos[so.body]
    for app in scene.objects.values():
        if app.kind != APPLIANCE:
            continue
        q, (ax, ay, az) = scene.data.xpos[app.body], app.spec.size
        if abs(p[0] - q[0]) <= ax and abs(p[1] - q[1]) <= ay and 0 <= p[2] - (q[2] + az) <= 0.25:
            return app.label
    return None


def _holds(scene: Scene, vessel: str) -> bool:
    return any(h == vessel for h in scene.holders.values())


def _note(fam: str, table_fam: str) -> str:
    return "" if fam == table_fam else f"{table_fam} executed as a {fam}"


def cut_labels(units: Iterable[FunctionalUnit]) -> list[str]:
    """Labels a cut-family unit of ``units`` may cut (every non-vessel input): they get pieces."""
    out: dict[str, None] = {}
    for u in units:
        if family_of(u.motion.name) == CUT and motion_base(u.motion.name) not in WHOLE_CUTS:
            for o in u.inputs:
                out.setdefault(o.label, None)
    return list(out)
