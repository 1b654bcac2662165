"""Reading a crease pattern from a file, whatever its format: FOLD or SVG, told by content.

Every place that accepts a pattern file (``--fold`` / ``--svg`` of the CLI, sweeps, the envs'
``fold=``, the viewer) reads it here, so each format works everywhere.
"""

from __future__ import annotations

import json
from pathlib import Path

from origami_sim.errors import OrigamiError
from origami_sim.patterns.sheet import Sheet, read_fold
from origami_sim.patterns.svg import looks_like_svg, read_svg
from origami_sim.patterns.trilattice import recognised_lattice


def read_pattern(path: Path, frame: int = 0, component: int | None = None) -> Sheet:
    """The crease pattern in ``path``: an SVG drawing (:mod:`origami_sim.patterns.svg`) where the
    text is SVG, else a FOLD file (:func:`origami_sim.patterns.sheet.read_fold`, which names what
    is wrong)."""
    what = str(path)
    try:
        with open(path, "rb") as fh:
            head = fh.read(4096)
    except OSError as err:
        raise OrigamiError(f"cannot read {what}: {err.strerror or err}") from None
    if looks_like_svg(head.decode("utf-8", errors="replace")):
        if frame != 0:
            raise OrigamiError(f"{what} is an SVG drawing, which has no frames: give --frame 0")
        return read_svg(Path(path), component=component)
    sheet = read_fold(Path(path), frame=frame, component=component)
    return _producer(Path(path), sheet) if component is None else sheet


def _producer(path: Path, sheet: Sheet) -> Sheet:
    """``sheet`` as its producer made it, where the file says which (``origami_sim:source``)
    and the pattern is that producer's (the n² lattice: its sheet, crease order and closed
    form); else as read."""
    data = path.read_bytes()
    if b"origami_sim:source" not in data:
        return sheet
    try:
        tag = json.loads(data).get("origami_sim:source")
    except (ValueError, AttributeError):
        return sheet
    return recognised_lattice(sheet, tag) or sheet
