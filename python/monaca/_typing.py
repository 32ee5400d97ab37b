"""Array types of the package's annotations (mypy, strict: see pyproject.toml).

numpy's shape typing is too weak to check the shapes of the arithmetic here (numpy's own
functions return arrays of any shape), so the annotations give the element type and the
docstrings the shapes; the core's stubs (_core.pyi) carry the shapes of what it returns.
"""

from __future__ import annotations

from typing import Any, Mapping, Optional, Type, TypeVar, cast

import numpy as np
import numpy.typing as npt


#: float64 arrays: positions, rotations, speeds, weights.
FloatArray = npt.NDArray[np.float64]
#: Integer arrays: frame indices, joint indices (the core hands out int32).
IntArray = npt.NDArray[np.integer[Any]]
#: Boolean masks.
BoolArray = npt.NDArray[np.bool_]
#: What functions taking arrays accept: anything numpy turns into one.
ArrayLike = npt.ArrayLike
#: A stage settings class of the core (KeyposeSettings, ViewSettings, …).
SettingsT = TypeVar("SettingsT")


def with_overrides(settings: Optional[SettingsT], cls: Type[SettingsT], overrides: Mapping[str, Any]) -> SettingsT:
    """``settings`` (default ``cls()``) with keyword overrides of its fields, as the
    functions taking ``settings=None, **overrides`` read them; a name that is no field is a
    SettingsError naming it (``"keyposes.windw"``)."""
    if settings is None:
        settings = cls()
    elif not isinstance(settings, cls):
        raise TypeError(f"settings must be a {cls.__name__}, got {type(settings).__name__}")
    return cast(SettingsT, cast(Any, settings).replace(**overrides)) if overrides else settings

__all__ = ["ArrayLike", "BoolArray", "FloatArray", "IntArray", "SettingsT", "with_overrides"]
