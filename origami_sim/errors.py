"""The package's one exception base.

Every error that bad input can cause is an :class:`OrigamiError`; the CLI turns it into one
line on stderr and exit status 2. Messages say what was wrong and list the valid choices.
"""

from __future__ import annotations

import math
from typing import Any


class OrigamiError(ValueError):
    """Bad input to origami_sim (a plate count, pattern, drive value, option...)."""


def finite_float(value: Any, what: str) -> float:
    """``value`` as a finite float, or the one-line error naming ``what`` it was for."""
    try:
        f = float(value)
    except (TypeError, ValueError):
        raise OrigamiError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(f):
        raise OrigamiError(f"{what} must be finite, got {value!r}")
    return f
