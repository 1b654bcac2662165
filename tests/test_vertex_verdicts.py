"""Fast verdicts from single vertices: a degree-4 vertex that cannot fold alone with its
signs refuses the sheet at once, and only then (never a rigidly foldable pattern)."""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest

from origami_sim.app.cli import main
from origami_sim.kinematics import rigid
from origami_sim.kinematics.rigid.vertices import _branches, degree4_refusal
from origami_sim.patterns.generators import map_fold, miura, single_vertex, waterbomb
from origami_sim.patterns.read import read_pattern

#: A map's fold drawn as Illustrator exports it (Origami Simulator's convention: black
#: boundary, blue valleys, red mountains; several subpaths per path, relative h/V moves):
#: four panels by two, three vertical lines V M V, the middle line's segments alternating.
MAP_SVG = """<?xml version="1.0" encoding="utf-8"?>
<svg version="1.1" xmlns="http://www.w3.org/2000/svg" x="0px" y="0px" width="800px"
  height="400px" viewBox="0 0 800 400">
<path fill="none" stroke="#000000" stroke-miterlimit="10" d="M800,400H0V0h800V400z"/>
<path fill="none" stroke="#0000FF" stroke-miterlimit="10" d="M200,0V400 M600,0V400 M0,200
  h200 M400,200h200"/>
<path fill="none" stroke="#FF0000" stroke-miterlimit="10" d="M400,0V400 M200,200h200
  M600,200h200"/>
</svg>
"""


def test_a_right_angle_vertex_folds_one_line_at_a_time() -> None:
    """Two straight creases crossing at right angles: the second-order cone is the two
    lines, each folding one straight crease and keeping the other flat."""
    d1, d2 = _branches(np.radians([90.0, 90.0, 90.0, 90.0]))  # type: ignore[misc]
    for d in (d1, d2):
        d = d / np.abs(d).max()
        moving = np.abs(d) > 1e-9
        assert moving.sum() == 2 and np.allclose(np.abs(d[moving]), 1.0)
        assert moving[0] == moving[2] and moving[1] == moving[3]  # one straight line each


@pytest.mark.parametrize("assign", ["MVVV", "VMMM", "MMVV", "MVMV", "MMMM"])
def test_every_assignment_of_a_right_angle_vertex_is_refused_at_once(assign: str) -> None:
    rs = rigid.rigid_sheet(single_vertex([90, 90, 90, 90], assign))
    err = degree4_refusal(rs)
    assert err is not None and "degree 4, sectors 90/90/90/90°" in str(err)
    with pytest.raises(rigid.NotRigidlyFoldable, match="cannot fold alone"):
        rigid.find_branch(rs)


def test_the_vertex_verdict_agrees_with_the_search() -> None:
    """Degree-4 vertices, flat-foldable and not, every M/V assignment: where the vertex
    verdict refuses, the sheet-wide search (its own route: Levenberg-Marquardt from many
    starts) finds no seed either; where the search finds one, the verdict never refused.
    Both ways, every assignment of a flat-foldable vertex and of one that is not (the
    measurement over 41 vertices is in the closing note of this change)."""
    vertices = [[62.0, 101.0, 118.0, 79.0], [70.0, 95.0, 105.0, 90.0]]
    refused = found = 0
    for sec in vertices:
        for assign in ("".join(p) for p in itertools.product("MV", repeat=4)):
            rs = rigid.rigid_sheet(single_vertex(list(sec), assign))
            verdict = degree4_refusal(rs)
            if verdict is None:
                rigid.find_branch(rs)  # decided by the search: it must find one
                found += 1
                continue
            refused += 1
            # The search, without the vertex verdict, must not find a seed either.
            from origami_sim.kinematics.rigid import branch

            saved = branch.degree4_refusal
            branch.degree4_refusal = lambda rs: None  # type: ignore[assignment]
            try:
                with pytest.raises(rigid.NotRigidlyFoldable):
                    branch.find_branch(rs, tries=0)
            finally:
                branch.degree4_refusal = saved
    # A degree-4 vertex has two branches, each with one sign pattern and its mirror: 4 of 16.
    assert found == 4 * len(vertices) and refused == 12 * len(vertices)


def test_rigidly_foldable_patterns_pass_the_vertex_verdict() -> None:
    for sheet in (miura(4, 3), miura(3, 3, 45.0, 1.0, 0.6), waterbomb(2, 2)):
        assert degree4_refusal(rigid.rigid_sheet(sheet)) is None


def test_a_large_map_fold_is_refused_by_its_first_vertex() -> None:
    """A 60x60 map fold (3,481 degree-4 vertices): refused naming its first interior vertex
    (its times are scripts/benchmark.py's, --only verdict)."""
    rs = rigid.rigid_sheet(map_fold(60, 60))
    with pytest.raises(rigid.NotRigidlyFoldable, match=r"vertex 62, degree 4"):
        rigid.find_branch(rs)


def test_a_map_fold_drawn_in_illustrator_is_refused_and_folds_with_compliant_panels(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "mapfold.svg"
    f.write_text(MAP_SVG)
    sheet = read_pattern(f)
    assert len(sheet.faces) == 8 and sheet.assignment.count("V") + sheet.assignment.count("M") == 10
    assert main(["analyze", "--fold", str(f), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["rigidly_foldable"] is False and "degree 4, sectors 90/90/90/90°" in res["reason"]
    assert main(["analyze", "--fold", str(f), "--panels", "auto", "--fold-percent", "0.2",
                 "--fold-steps", "2", "--json"]) == 0  # fmt: skip
    comp = json.loads(capsys.readouterr().out)
    assert comp["panels"] == "compliant" and comp["solved_to"] == pytest.approx(0.2)
    assert comp["steps"][-1]["max_strain"] > 0 and math.isfinite(comp["steps"][-1]["energy_J"])


def test_the_flat_dof_of_a_large_sheet_matches_the_dense_route() -> None:
    """Above DENSE_LIMIT creases the DOF comes from shift-invert eigenpairs of JᵀJ, started
    at the bound C - (rows that are not zero) (at flat: C - 2·V_int, one eigsh call where
    doubling from 12 took five: 11 s -> 1.8 s on the 75x75 map fold); the 36x36 map fold
    (2,520 creases) gives the dense SVD route's count."""
    from origami_sim.kinematics.rigid import mobility
    from origami_sim.kinematics.rigid.closure import closure

    rs = rigid.rigid_sheet(map_fold(36, 36))
    assert rs.n_creases > mobility.DENSE_LIMIT
    flat = np.zeros(rs.n_creases)
    _, J = closure(rs, flat)
    assert rigid.dof(rs, flat) == mobility._null_dense(J, mobility.RANK_RTOL).shape[1] == 70


def test_a_miura_drawn_to_a_few_digits_is_refused_with_the_reason() -> None:
    """Origami Simulator's Miura-ori, read as drawn, has vertices 0.001 units (1e-5 of its
    cells) off their rows where a line's end and the next line's start were rounded apart;
    a Miura-ori is an over-constrained quad mesh, rigidly foldable only on its special
    geometry, so as drawn it has no rigid motion (its rows made exact, it folds). The refusal
    says that a drawing's rounding is the likely cause, and a design far from it is not
    told so."""
    exact = miura(3, 3, 80.0)
    rigid.find_branch(rigid.rigid_sheet(exact))  # folds: the generator's geometry is exact
    k = 4 * 2 + 2  # an interior vertex (row 2, column 2)

    def moved(dy: float) -> rigid.RigidSheet:
        V = exact.vertices.copy()
        V[k, 1] += dy
        return rigid.rigid_sheet(dataclasses.replace(exact, vertices=V))

    with pytest.raises(rigid.NotRigidlyFoldable, match=r"flat-foldability.*drawing rounded"):
        rigid.find_branch(moved(1e-5))
    with pytest.raises(rigid.NotRigidlyFoldable) as e:
        rigid.find_branch(moved(0.05))  # a different design: no such hint
    assert "drawing rounded" not in str(e.value)
