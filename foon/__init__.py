"""foon: retrieve FOON task trees, execute them in headless MuJoCo, record every step."""

from foon.errors import Diagnostic, FoonError
from foon.model import FoonObject, FunctionalUnit, Motion, State

__version__ = "0.1.0"

__all__ = ["Diagnostic", "FoonError", "FoonObject", "FunctionalUnit", "Motion", "State", "__version__"]
