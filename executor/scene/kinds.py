"""What a FOON label is physically: the label → kind table and its fallbacks.

A kind says how the scene builder draws a label (``executor.scene.builder``) and which roles it can take
in a motion primitive (``executor.motion``):

* ``container`` — an open vessel with a floor and four walls (bowl, pot, cup, jar, blender jar…);
  flat ones (board, plate, tray) have low walls, and sheets (foil, wrap, parchment, napkin) are a thin
  slab with no walls at all (:attr:`KindSpec.flat`);
* ``utensil`` — a thin free body the gripper carries as a tool (knife, spoon, whisk…);
* ``appliance`` — a static box with a knob on a hinge joint (mixer, stove, oven, blender base…); what
  is ``in [appliance]`` stands on its top (the pot on the stove, the jar on the blender);
* ``fixture`` — a static part of the kitchen that holds things but is never carried (sink, scale, the
  table itself): a static open vessel or slab;
* ``ingredient`` — a small free body (a piece of food);
* ``particle`` — a liquid or powder: a few small spheres inside their container (or a piece when it
  has no container in the scene);
* ``generic`` — a label none of the rules knows: a grey box, reported once by the run loop.

Resolution order (first match wins): the exact table :data:`TABLE`; the last word of the label in
:data:`TABLE` (``"red onion"`` → ``onion``); keyword rules :data:`KEYWORDS` on any word;
membership in the utensils list (a utensil, or a container when its name says vessel); otherwise
``generic``. Every step is a pure function of the label, so the same tree always gives the same scene.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from foon.model import norm

CONTAINER = "container"
UTENSIL = "utensil"
APPLIANCE = "appliance"
INGREDIENT = "ingredient"
PARTICLE = "particle"
FIXTURE = "fixture"
GENERIC = "generic"


@dataclass(frozen=True)
class KindSpec:
    """How one label is drawn.

    ``size`` is the half extents ``(x, y, z)`` of the body's bounding box in metres; for a container the
    inner half widths are ``size[0] - wall`` and ``size[1] - wall``. ``rule`` names the resolution step
    that chose it (``table``, ``head word``, ``keyword``, ``utensils list``, ``fallback``).
    """

    kind: str
    size: tuple[float, float, float]
    rgba: tuple[float, float, float, float]
    rule: str = "table"
    wall: float = 0.006

    @property
    def flat(self) -> bool:
        """A sheet (foil, wrap, parchment): too thin for walls, drawn as a slab."""
        return self.kind in (CONTAINER, FIXTURE) and self.size[2] < 2 * self.wall

    @property
    def floor(self) -> float:
        """Half thickness of a vessel's floor (the whole slab of a sheet)."""
        return self.size[2] if self.flat else self.wall

    @property
    def known(self) -> bool:
        return self.kind != GENERIC

    @property
    def shape(self) -> str:
        return "box"


def _c(hx: float, hy: float, hz: float, rgba: tuple[float, float, float, float]) -> KindSpec:
    return KindSpec(CONTAINER, (hx, hy, hz), rgba)


def _u(hx: float, hy: float, hz: float, rgba: tuple[float, float, float, float]) -> KindSpec:
    return KindSpec(UTENSIL, (hx, hy, hz), rgba)


def _a(hx: float, hy: float, hz: float, rgba: tuple[float, float, float, float]) -> KindSpec:
    return KindSpec(APPLIANCE, (hx, hy, hz), rgba)


def _f(hx: float, hy: float, hz: float, rgba: tuple[float, float, float, float]) -> KindSpec:
    return KindSpec(FIXTURE, (hx, hy, hz), rgba)


def _i(h: float, rgba: tuple[float, float, float, float]) -> KindSpec:
    return KindSpec(INGREDIENT, (h, h, h), rgba)


def _slab(hx: float, hy: float, hz: float, rgba: tuple[float, float, float, float]) -> KindSpec:
    return KindSpec(INGREDIENT, (hx, hy, hz), rgba)


def _p(rgba: tuple[float, float, float, float]) -> KindSpec:
    return KindSpec(PARTICLE, (0.011, 0.011, 0.011), rgba)


GLASS = (0.75, 0.85, 0.95, 0.6)
CERAMIC = (0.92, 0.92, 0.88, 1.0)
STEEL = (0.62, 0.64, 0.68, 1.0)
WOOD = (0.66, 0.47, 0.28, 1.0)
PLASTIC = (0.30, 0.45, 0.80, 1.0)
DARK = (0.20, 0.20, 0.22, 1.0)
WHITE = (0.97, 0.97, 0.95, 1.0)

_BOWL = _c(0.085, 0.085, 0.04, CERAMIC)
_POT = _c(0.10, 0.10, 0.06, STEEL)
LID_OVERHANG = 0.01  # m: a lid is this much wider than its vessel on every side
_PAN = _c(0.11, 0.11, 0.025, DARK)
_BLENDER_JAR = _c(0.07, 0.07, 0.10, GLASS)
_PROCESSOR = _c(0.08, 0.08, 0.08, GLASS)  # the food processor and its bowl, which its lid covers
_FLAT = _c(0.12, 0.08, 0.012, WOOD)
_CUP = _c(0.04, 0.04, 0.05, CERAMIC)
_BOTTLE = _c(0.035, 0.035, 0.07, GLASS)
_KNIFE = _u(0.10, 0.012, 0.005, STEEL)
_SPOON = _u(0.08, 0.012, 0.006, STEEL)
_BOX_APPLIANCE = _a(0.10, 0.10, 0.08, (0.85, 0.85, 0.85, 1.0))
_FRUIT = _i(0.025, (0.95, 0.75, 0.20, 1.0))
_VEG = _i(0.025, (0.30, 0.65, 0.25, 1.0))
_MEAT = _i(0.028, (0.75, 0.35, 0.30, 1.0))
_BREAD = _i(0.03, (0.85, 0.65, 0.40, 1.0))
_LIQUID = _p((0.95, 0.95, 0.90, 0.9))
_OIL = _p((0.85, 0.75, 0.20, 0.9))
_POWDER = _p((0.98, 0.97, 0.95, 1.0))
_SPICE = _p((0.55, 0.35, 0.20, 1.0))

#: Exact labels. Containers are open vessels; ``blender`` is drawn as a vessel (its jar) so it can be
#: poured from; appliances that are switched on/off have a knob.
TABLE: dict[str, KindSpec] = {
    # vessels
    "bowl": _BOWL,
    "salad bowl": _c(0.10, 0.10, 0.045, CERAMIC),
    "mixing bowl": _c(0.10, 0.10, 0.05, STEEL),
    "pot": _POT,
    "saucepan": _POT,
    "double boiler": _POT,
    "pan": _PAN,
    "frying pan": _PAN,
    "cooking pan": _PAN,
    "skillet": _PAN,
    "griddle": _PAN,
    "muffin pan": _PAN,
    "cup": _CUP,
    "mug": _CUP,
    "measuring cup": _CUP,
    "muffin cup": _c(0.03, 0.03, 0.025, WHITE),
    "glass": _c(0.05, 0.05, 0.06, GLASS),
    "drinking glass": _c(0.045, 0.045, 0.06, GLASS),
    "highball glass": _c(0.04, 0.04, 0.07, GLASS),
    "shot glass": _c(0.025, 0.025, 0.03, GLASS),
    "jigger": _c(0.025, 0.025, 0.03, STEEL),
    "jar": _c(0.045, 0.045, 0.06, GLASS),
    "jug": _c(0.05, 0.05, 0.08, GLASS),
    "pitcher": _c(0.05, 0.05, 0.08, GLASS),
    "bottle": _BOTTLE,
    "carton": _c(0.04, 0.04, 0.08, WHITE),
    "can": _c(0.04, 0.04, 0.05, STEEL),
    "tin can": _c(0.04, 0.04, 0.05, STEEL),
    "packet": _c(0.05, 0.03, 0.04, (0.9, 0.6, 0.3, 1.0)),
    "bag": _c(0.06, 0.04, 0.05, (0.9, 0.9, 0.9, 0.8)),
    "plastic bag": _c(0.06, 0.04, 0.05, (0.9, 0.9, 0.9, 0.8)),
    "box": _c(0.06, 0.05, 0.05, (0.8, 0.7, 0.5, 1.0)),
    "container": _c(0.06, 0.06, 0.05, PLASTIC),
    "shaker": _c(0.025, 0.025, 0.05, GLASS),
    "pepper mill": _c(0.025, 0.025, 0.06, WOOD),
    "grinder": _c(0.04, 0.04, 0.06, STEEL),
    "strainer": _c(0.08, 0.08, 0.03, STEEL),
    "colander": _c(0.09, 0.09, 0.04, STEEL),
    "bucket": _c(0.09, 0.09, 0.08, PLASTIC),
    "bin": _c(0.09, 0.09, 0.08, DARK),
    "trash bin": _c(0.09, 0.09, 0.08, DARK),
    "mortar": _c(0.05, 0.05, 0.035, (0.5, 0.5, 0.5, 1.0)),
    "blender jar": _BLENDER_JAR,
    "blender cup": _c(0.05, 0.05, 0.08, GLASS),
    "food processor": _PROCESSOR,
    "teapot": _c(0.06, 0.06, 0.07, CERAMIC),
    "baking dish": _c(0.12, 0.09, 0.03, CERAMIC),
    "spray bottle": _c(0.03, 0.03, 0.07, PLASTIC),
    "glass tray": _c(0.14, 0.10, 0.012, GLASS),
    "pizza pan": _c(0.13, 0.13, 0.01, STEEL),
    "food processor bowl": _c(_PROCESSOR.size[0], _PROCESSOR.size[1], 0.06, GLASS),
    "rice cooker": _c(0.09, 0.09, 0.08, WHITE),
    # flat vessels
    "cutting board": _FLAT,
    "board": _FLAT,
    "plate": _c(0.10, 0.10, 0.01, WHITE),
    "tray": _c(0.14, 0.10, 0.012, STEEL),
    "baking tray": _c(0.14, 0.10, 0.012, STEEL),
    "wire rack": _c(0.14, 0.10, 0.01, STEEL),
    "surface": _c(0.14, 0.10, 0.012, WOOD),
    "parchment": _c(0.12, 0.09, 0.004, WHITE),
    "parchment paper": _c(0.12, 0.09, 0.004, WHITE),
    "napkin": _c(0.08, 0.08, 0.004, WHITE),
    "aluminium foil": _c(0.12, 0.09, 0.004, STEEL),
    "foil": _c(0.12, 0.09, 0.004, STEEL),
    "saran wrap": _c(0.12, 0.09, 0.004, GLASS),
    "plastic wrap": _c(0.12, 0.09, 0.004, GLASS),
    "aluminium": _c(0.12, 0.09, 0.004, STEEL),
    "wrapper": _c(0.06, 0.06, 0.003, WHITE),
    "dumpling wrapper": _c(0.04, 0.04, 0.002, WHITE),
    "spring roll sheet": _c(0.07, 0.07, 0.002, WHITE),
    "wrapping paper": _c(0.12, 0.09, 0.003, WHITE),
    "sheet": _c(0.12, 0.09, 0.003, WHITE),
    "baking try": _c(0.14, 0.10, 0.012, STEEL),  # sic, as written in the data
    # fixtures: static, never carried
    "table": _f(0.14, 0.10, 0.004, WOOD),
    "sink": _f(0.12, 0.10, 0.05, STEEL),
    "scale": _f(0.08, 0.08, 0.01, DARK),
    # utensils and tools
    "knife": _KNIFE,
    "pizza cutter": _KNIFE,
    "scissors": _KNIFE,
    "peeler": _KNIFE,
    "grater": _u(0.07, 0.03, 0.008, STEEL),
    "spoon": _SPOON,
    "tablespoon": _SPOON,
    "table spoon": _SPOON,
    "teaspoon": _u(0.06, 0.01, 0.005, STEEL),
    "serving spoon": _SPOON,
    "tong": _u(0.09, 0.015, 0.008, STEEL),
    "chopstick": _u(0.10, 0.004, 0.004, WOOD),
    "pestle": _u(0.05, 0.015, 0.015, (0.5, 0.5, 0.5, 1.0)),
    "mandoline": _u(0.10, 0.04, 0.01, PLASTIC),
    "scrapper": _u(0.06, 0.03, 0.005, PLASTIC),  # sic, as written in the data
    "garlic pres": _u(0.07, 0.02, 0.01, STEEL),  # sic
    "pan cover": _u(0.09, 0.09, 0.008, STEEL),
    "egg beater": _u(0.08, 0.015, 0.015, STEEL),
    "ladle": _u(0.09, 0.02, 0.008, STEEL),
    "scoop": _SPOON,
    "spatula": _u(0.09, 0.02, 0.005, DARK),
    "turner": _u(0.09, 0.02, 0.005, DARK),
    "grill spatula": _u(0.09, 0.02, 0.005, DARK),
    "cake server": _u(0.08, 0.02, 0.005, STEEL),
    "scraper": _u(0.06, 0.03, 0.005, PLASTIC),
    "skimmer": _u(0.09, 0.02, 0.006, STEEL),
    "whisk": _u(0.08, 0.015, 0.015, STEEL),
    "fork": _u(0.08, 0.01, 0.005, STEEL),
    "tongs": _u(0.09, 0.015, 0.008, STEEL),
    "brush": _u(0.07, 0.012, 0.008, WOOD),
    "masher": _u(0.08, 0.03, 0.01, STEEL),
    "muddler": _u(0.08, 0.012, 0.012, WOOD),
    "rolling pin": _u(0.12, 0.02, 0.02, WOOD),
    "toothpick": _u(0.03, 0.003, 0.003, WOOD),
    "dropper": _u(0.04, 0.008, 0.008, GLASS),
    "garlic press": _u(0.07, 0.02, 0.01, STEEL),
    "squeezer": _u(0.05, 0.03, 0.015, PLASTIC),
    "can opener": _u(0.06, 0.02, 0.01, STEEL),
    "hand": _u(0.05, 0.03, 0.015, (0.9, 0.75, 0.65, 1.0)),
    # a lid rests on its vessel's rim with LID_OVERHANG to spare on every side: a narrower one fell in
    # onto the food (course cilantro-lime rice FU 34: the pot lid 1.2 cm inside a pot 18.8 cm wide
    # inside), one as wide as the pot slipped 6 mm when the pot was moved and wedged between its walls
    "pot lid": _u(_POT.size[0] + LID_OVERHANG, _POT.size[1] + LID_OVERHANG, 0.008, STEEL),
    "pan lid": _u(_PAN.size[0] + LID_OVERHANG, _PAN.size[1] + LID_OVERHANG, 0.008, STEEL),
    # a blender's lid fits its jar (the widest vessel it covers: on the narrower blender cup it rests on
    # the rim too); 12 cm wide, it fell into a 12.8 cm jar onto the soup, lay tilted on the heap and
    # tipped away under the gripper that came to take it off (official 0011 easy tomato soup FU 76)
    "blender lid": _u(_BLENDER_JAR.size[0] + LID_OVERHANG, _BLENDER_JAR.size[1] + LID_OVERHANG, 0.01, DARK),
    "blender cover": _u(_BLENDER_JAR.size[0] + LID_OVERHANG, _BLENDER_JAR.size[1] + LID_OVERHANG, 0.01, DARK),
    "food processor lid": _u(
        _PROCESSOR.size[0] + LID_OVERHANG, _PROCESSOR.size[1] + LID_OVERHANG, 0.01, DARK
    ),
    "cooking spray": _u(0.025, 0.025, 0.06, STEEL),
    "spray": _u(0.025, 0.025, 0.06, STEEL),
    "spray can": _u(0.025, 0.025, 0.06, STEEL),
    # appliances
    "blender": _a(0.08, 0.08, 0.05, DARK),  # the motor base; the jar stands on it
    "mixer": _a(0.08, 0.06, 0.07, (0.9, 0.3, 0.3, 1.0)),
    "hand mixer": _a(0.07, 0.05, 0.06, (0.9, 0.3, 0.3, 1.0)),
    "stove": _a(0.15, 0.12, 0.04, DARK),
    "oven": _a(0.16, 0.14, 0.12, DARK),
    "microwave": _a(0.14, 0.10, 0.09, (0.8, 0.8, 0.8, 1.0)),
    "toaster": _a(0.08, 0.06, 0.07, STEEL),
    "grill": _a(0.14, 0.10, 0.04, DARK),
    "refrigerator": _a(0.14, 0.12, 0.16, WHITE),
    "fridge": _a(0.14, 0.12, 0.16, WHITE),
    "faucet": _a(0.04, 0.04, 0.08, STEEL),
    "kettle": _a(0.06, 0.06, 0.08, STEEL),
    "coffee maker": _a(0.07, 0.07, 0.10, DARK),
    "burner": _a(0.10, 0.10, 0.02, DARK),
    # liquids and powders
    "water": _p((0.55, 0.75, 0.95, 0.7)),
    "milk": _LIQUID,
    "heavy cream": _LIQUID,
    "cream": _LIQUID,
    "whipping cream": _LIQUID,
    "yogurt": _LIQUID,
    "olive oil": _OIL,
    "oil": _OIL,
    "vegetable oil": _OIL,
    "canola oil": _OIL,
    "sesame oil": _OIL,
    "vinegar": _p((0.7, 0.4, 0.3, 0.8)),
    "soy sauce": _p((0.25, 0.12, 0.05, 0.9)),
    "lemon juice": _p((0.95, 0.95, 0.5, 0.8)),
    "juice": _p((0.95, 0.6, 0.2, 0.8)),
    "honey": _p((0.9, 0.65, 0.1, 0.9)),
    "syrup": _p((0.6, 0.3, 0.1, 0.9)),
    "sugar": _POWDER,
    "brown sugar": _p((0.7, 0.5, 0.3, 1.0)),
    "salt": _POWDER,
    "flour": _POWDER,
    "baking soda": _POWDER,
    "baking powder": _POWDER,
    "pepper": _SPICE,
    "black pepper": _SPICE,
    "cinnamon": _SPICE,
    "paprika": _p((0.8, 0.25, 0.1, 1.0)),
    "oregano": _p((0.35, 0.5, 0.2, 1.0)),
    "rice": _POWDER,
    "coffee": _p((0.3, 0.18, 0.1, 1.0)),
    # pieces of food
    "banana": _i(0.03, (0.98, 0.88, 0.35, 1.0)),
    "strawberry": _i(0.018, (0.9, 0.15, 0.2, 1.0)),
    "apple": _i(0.03, (0.8, 0.15, 0.15, 1.0)),
    "lemon": _i(0.025, (0.98, 0.92, 0.3, 1.0)),
    "lime": _i(0.022, (0.4, 0.8, 0.2, 1.0)),
    "orange": _i(0.03, (0.98, 0.6, 0.1, 1.0)),
    "tomato": _i(0.028, (0.9, 0.2, 0.15, 1.0)),
    "lettuce": _i(0.032, (0.5, 0.85, 0.35, 1.0)),
    "cucumber": _i(0.025, (0.2, 0.55, 0.2, 1.0)),
    "onion": _i(0.028, (0.85, 0.75, 0.6, 1.0)),
    "garlic": _i(0.015, (0.95, 0.95, 0.85, 1.0)),
    "potato": _i(0.03, (0.75, 0.6, 0.4, 1.0)),
    "sweet potato": _i(0.03, (0.75, 0.4, 0.3, 1.0)),
    "carrot": _i(0.02, (0.95, 0.5, 0.1, 1.0)),
    "egg": _i(0.022, (0.97, 0.93, 0.85, 1.0)),
    "butter": _i(0.02, (0.98, 0.92, 0.6, 1.0)),
    "cheese": _i(0.025, (0.98, 0.85, 0.35, 1.0)),
    # flat foods are slabs, as they lie in a recipe: a slice of bread (43 of the 70 bread inputs of
    # the course FOON are sliced), a tortilla, a rack of ribs; what is spread, sprinkled or sprayed
    # on them lands on their top
    "bread": _slab(0.05, 0.05, 0.008, (0.85, 0.65, 0.40, 1.0)),
    "tortilla": _slab(0.07, 0.07, 0.003, (0.93, 0.85, 0.62, 1.0)),
    # a pizza dough is rolled flat before anything is laid on it (official 0082, 0085 and the course
    # FOON's pizza): as a 6 cm cube its top held the sea salt and pepper, and the onion and bacon put
    # on it next fell off (0085 FU 81, 0/3 of each); it fits the 13 cm bowl it is mixed in
    "pizza dough": _slab(0.06, 0.06, 0.01, (0.93, 0.82, 0.55, 1.0)),
    "rib": _slab(0.07, 0.04, 0.015, (0.75, 0.35, 0.30, 1.0)),
    "ribs": _slab(0.07, 0.04, 0.015, (0.75, 0.35, 0.30, 1.0)),
    # the food: in both data sets a bare "wrap" is a rolled tortilla (plastic wrap is "plastic wrap"
    # or "saran wrap")
    "wrap": _slab(0.07, 0.035, 0.02, (0.93, 0.85, 0.62, 1.0)),
    "chicken": _MEAT,
    "beef": _MEAT,
    "pork": _MEAT,
    "bacon": _MEAT,
    "fish": _i(0.03, (0.85, 0.6, 0.55, 1.0)),
    "ice": _i(0.015, (0.85, 0.95, 1.0, 0.7)),
    "bell pepper": _VEG,
    "green pepper": _VEG,
    "red pepper": _VEG,
    "sweet pepper": _VEG,
    "chili pepper": _i(0.015, (0.85, 0.1, 0.1, 1.0)),
    "jalapeno": _i(0.015, (0.2, 0.6, 0.2, 1.0)),
    "green chilli": _i(0.015, (0.2, 0.6, 0.2, 1.0)),
    "tea bag": _i(0.02, (0.85, 0.8, 0.7, 1.0)),
    "avocado": _VEG,
    "zucchini": _VEG,
    "watermelon": _i(0.04, (0.3, 0.6, 0.3, 1.0)),
    "tofu": _i(0.025, WHITE),
    "item": _i(0.025, (0.6, 0.6, 0.6, 1.0)),
}

#: Keyword rules on any word of the label, in order: the first rule with a matching word wins.
KEYWORDS: tuple[tuple[frozenset[str], KindSpec], ...] = tuple(
    (frozenset(words.split()), spec)
    for words, spec in (
        ("bowl pot jar cup mug glass glas bottle jug pitcher carton can teapot", _BOWL),
        ("pan skillet wok", _PAN),
        ("board plate tray sheet dish platter", _FLAT),
        ("knife cutter slicer peeler", _KNIFE),
        ("spoon spatula whisk fork ladle tongs", _SPOON),
        ("oven stove mixer microwave toaster cooker maker processor fryer", _BOX_APPLIANCE),
        (
            "oil juice sauce milk cream water broth stock vinegar wine syrup vodka rum gin tequila whiskey",
            _LIQUID,
        ),
        (
            "liqueur beer tea soda vinaigrette dressing soup cocktail smoothie batter mixture puree custard "
            "extract essence",  # vanilla extract: a generic solid was carried, not poured (course muffin)
            _LIQUID,
        ),
        ("sugar salt flour powder spice seasoning seed seeds flakes", _POWDER),
        ("pepper cinnamon cumin paprika oregano basil parsley thyme herbs", _SPICE),
        ("berry berries fruit apple pear peach mango grape grapes melon cherry pineapple", _FRUIT),
        ("onion tomato potato carrot lettuce cabbage celery olive olives bean beans peas corn", _VEG),
        ("broccoli spinach mushroom mushrooms leaves greens cilantro scallion scallions dill mint", _VEG),
        ("rosemary chives chive ginger zest radish shallot arugula escarole sprout sprouts", _VEG),
        ("zucchini avocado jalapeno chipotle pickle seaweed lentil soybean edamame pea galangal", _VEG),
        ("coriander tarragon marjoram nutmeg clove cornmeal cornflour oat bulgur breadcrumb yeast", _POWDER),
        ("parmesan mozzarella cheddar gruyere ricotta gouda feta", _FRUIT),
        ("blueberry cranberry raisin walnut peanut flaxseed", _FRUIT),
        ("tuna turkey anchovy rib ribs beefsteak porkchop patty", _MEAT),
        ("chicken beef pork bacon ham sausage meat steak fish shrimp salmon", _MEAT),
        ("bread toast bun tortilla dough pasta noodles macaroni spaghetti sandwich burger pizza", _BREAD),
        ("muffin cake pancake waffle cookie pie noodle linguine penne ramen raman loaf biscuit", _BREAD),
        ("dumpling gyoza quesadilla enchilada omelette frittata croquette kofta hashbrown brownie", _BREAD),
        ("salad coleslaw onigiri fudge matzo crouton wafer", _BREAD),
        ("cheese butter egg eggs chocolate nut nuts almond almonds", _FRUIT),
    )
)

_VESSEL_WORDS = frozenset(("bowl", "pot", "jar", "cup", "glass", "bottle", "pan", "tray", "board", "plate"))
#: a utensils-list label is a utensil unless its name says vessel or fixture
_FIXTURE_WORDS = frozenset(("table", "counter", "countertop", "sink"))
_GENERIC = KindSpec(GENERIC, (0.03, 0.03, 0.03), (0.55, 0.55, 0.55, 1.0), rule="fallback")


def classify(label: str, utensils: Iterable[str] = ()) -> KindSpec:
    """The kind of ``label`` (see the module docstring for the resolution order)."""
    lab = norm(label)
    spec = TABLE.get(lab)
    if spec is not None:
        return spec
    words = lab.replace("-", " ").split()
    if words and words[-1] in TABLE:
        return _with_rule(TABLE[words[-1]], "head word")
    for keys, kspec in KEYWORDS:
        if any(w in keys for w in words):
            return _with_rule(kspec, "keyword")
    if lab in {norm(u) for u in utensils}:
        if any(w in _FIXTURE_WORDS for w in words):
            return _with_rule(TABLE["table"], "utensils list")
        base = _BOWL if any(w in _VESSEL_WORDS for w in words) else _SPOON
        return _with_rule(base, "utensils list")
    return _GENERIC


def _with_rule(spec: KindSpec, rule: str) -> KindSpec:
    return KindSpec(spec.kind, spec.size, spec.rgba, rule, spec.wall)
