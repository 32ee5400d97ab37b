"""Array types of the package's annotations (mypy, strict: see pyproject.toml).

numpy's shape typing is too weak to check the shapes of the arithmetic here (numpy's own
functions return arrays of any shape), so the annotations give the element type and the
docstrings the shapes; the core's stubs (_core.pyi) carry the shapes of what it returns.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

#: float64 arrays: positions, rotations, speeds, weights.
FloatArray = npt.NDArray[np.float64]
#: Integer arrays: frame indices, joint indices (the core hands out int32).
IntArray = npt.NDArray[np.integer[Any]]
#: Boolean masks.
BoolArray = npt.NDArray[np.bool_]
#: What functions taking arrays accept: anything numpy turns into one.
ArrayLike = npt.ArrayLike
#: A settings dataclass (KeyposeSettings, ViewSettings, …).
SettingsT = TypeVar("SettingsT", bound="DataclassInstance")

__all__ = ["ArrayLike", "BoolArray", "FloatArray", "IntArray", "SettingsT"]
