"""Reading a crease pattern from a file, whatever its format: FOLD or SVG, told by content.

Every place that accepts a pattern file (``--fold`` / ``--svg`` of the CLI, sweeps, the envs'
``fold=``, the viewer) reads it here, so each format works everywhere.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from origami_sim.errors import OrigamiError
from origami_sim.patterns.sheet import Sheet, fold_document, fold_sheet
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
    doc = fold_document(Path(path))  # read once: the sheet and its producer's tag
    sheet = fold_sheet(doc, what, frame=frame, component=component)
    return _producer(doc, sheet) if component is None else sheet


def _producer(doc: dict[str, Any], sheet: Sheet) -> Sheet:
    """``sheet`` as its producer made it, where the document says which
    (``origami_sim:source``) and the pattern is that producer's (the n² lattice: its sheet,
    crease order and closed form); else as read."""
    tag = doc.get("origami_sim:source")
    return sheet if tag is None else recognised_lattice(sheet, tag) or sheet
