"""The package's one exception base.

Every error that bad input can cause is an :class:`OrigamiError`; the CLI turns it into one
line on stderr and exit status 2. Messages say what was wrong and list the valid choices.
"""

from __future__ import annotations


class OrigamiError(ValueError):
    """Bad input to origami_sim (a plate count, pattern, drive value, option...)."""
