"""analyze and angles with panels that bend (--panels compliant|auto): the quasi-static
bar-and-hinge solution without MuJoCo, and the fold-reached measure across ±180°."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from origami_sim.app.cli import main
from origami_sim.kinematics import compliant as bh
from origami_sim.kinematics.compliant_analysis import reached
from origami_sim.patterns.generators import miura


def _json(capsys: pytest.CaptureFixture[str]) -> dict:  # type: ignore[type-arg]
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])  # type: ignore[no-any-return]


def test_fold_reached_reads_a_crease_at_180_degrees_on_either_side() -> None:
    """A sheet folded flat has its valleys at +180° and its mountains at -180°; floating point
    puts some of them on the other side of the circle. The fold reached is 1 either way (a
    plain projection read 0.667 for the 3x3 Miura-ori folded flat, and the compliant job's
    fold_reached with it), and a crease folded against its target still counts against."""
    model = bh.bar_and_hinge(miura(3, 3), bh.Compliance())
    t = model.target[model.creases]
    assert np.allclose(np.abs(t), math.pi)
    eps = 1e-9
    flipped = -t + np.sign(t) * eps  # each one just across ±180° from its target
    assert reached(model, t) == pytest.approx(1.0)
    assert reached(model, flipped) == pytest.approx(1.0, abs=1e-6)
    assert reached(model, 0.4 * t) == pytest.approx(0.4)
    assert reached(model, -0.1 * t) == pytest.approx(-0.1)


def test_analyze_a_rigidly_foldable_pattern_with_compliant_panels(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A Miura-ori folds to its percent with next to no strain, all the way to flat-folded."""
    args = ["analyze", "--miura", "3x3", "--panels", "compliant", "--fold-steps", "5", "--json"]
    assert main(args) == 0
    res = _json(capsys)
    assert res["panels"] == "compliant" and res["triangles"] == 18 and res["creases"] == 12
    steps = res["steps"]
    assert [s["fold_percent"] for s in steps] == pytest.approx([0.2, 0.4, 0.6, 0.8, 1.0])
    for s in steps:
        assert s["fold_reached"] == pytest.approx(s["fold_percent"], abs=0.03)
        assert s["max_strain"] < 1e-4
        # Its corners hardly change either (a rigid Miura-ori's triangles keep their angles).
        assert 0 <= s["mean_face_strain"] <= s["max_face_strain"] < 1e-3
    assert res["solved_to"] == pytest.approx(1.0)
    assert main(args[:-1]) == 0
    assert "face strain" in capsys.readouterr().out


def test_the_quasi_static_answer_takes_the_stiffness_simulate_takes(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """analyze and angles take --stiffness as simulate does: Origami Simulator's settings give
    its model (the same stiffness as the bar-and-hinge model built with them), not the
    sheet's; with rigid panels it is refused."""
    base = ["analyze", "--miura", "3x3", "--panels", "compliant", "--fold-steps", "2", "--json"]
    got = {}
    for name in ("sheet", "origami-simulator"):
        assert main([*base, "--stiffness", name]) == 0
        got[name] = _json(capsys)["stiffness"]
    os_model = bh.bar_and_hinge(miura(3, 3), bh.Compliance.origami_simulator())
    assert got["origami-simulator"]["crease_median_Nm_per_rad"] == pytest.approx(
        float(np.median(os_model.k_hinge[os_model.creases]))
    )
    assert got["origami-simulator"]["bar_median_N_per_m"] == pytest.approx(
        float(np.median(os_model.k_bar))
    )
    assert got["sheet"] != got["origami-simulator"]
    assert main([*base, "--stiffness", "origami-simulator"]) == 0
    assert _json(capsys)["units"] == "origami-simulator"  # its energies are in its units
    assert main([*base]) == 0
    assert _json(capsys)["units"] == "SI"
    assert main([*base[:-1], "--stiffness", "origami-simulator"]) == 0
    assert "energy [OS]" in capsys.readouterr().out
    assert main(["angles", "--miura", "3x3", "--panels", "compliant", "--stiffness",
                 "origami-simulator", "--fold-percent", "0.5", "--json"]) == 0  # fmt: skip
    assert _json(capsys)["states"][0]["solved"]
    assert main(["analyze", "--miura", "3x3", "--stiffness", "origami-simulator"]) == 2
    err = capsys.readouterr().err
    assert "--stiffness and --crease-target are compliant panels'" in err and err.count("\n") == 1


def test_per_crease_targets(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """--crease-target sets a crease's own target in place of the file's. The MMMV vertex's
    straight line of mountains c0, c2 folds as one line: with c0's target -90° and c2's
    -180° their rest angles at percent 0.5 are -45° and -90°, and two equal springs on one
    straight crease meet half way, at -67.5°, in the reference and in MuJoCo; the FOLD file
    the run writes keeps the target it was given. Bad names, signs and forms are refused."""
    base = ["--vertex", "90,90,90,90", "--assign", "MMMV", "--panels", "compliant"]
    assert main(["angles", *base, "--fold-percent", "0.5", "--crease-target", "c0=-90",
                 "--json"]) == 0  # fmt: skip
    cr = _json(capsys)["states"][0]["creases"]
    assert cr["c0"]["fold_angle_deg"] == pytest.approx(-67.5, abs=0.05)
    assert cr["c2"]["fold_angle_deg"] == pytest.approx(cr["c0"]["fold_angle_deg"], abs=1e-4)
    out = tmp_path / "run"
    run = ["simulate", *base, "--fold-percent", "0.5", "--fold-steps", "2", "--crease-target"]
    assert main([*run, "c0=-90", "--no-video", "--json", "--out", str(out)]) == 0
    assert _json(capsys)["status"] == "passed"
    import csv

    with (out / "angles.csv").open() as f:
        last = list(csv.DictReader(f))[-1]
    assert float(last["c0_fold_measured_deg"]) == pytest.approx(-67.5, abs=0.1)
    doc = json.loads((out / "fold.fold").read_text())
    names = doc.get("origami_sim:edges_name") or [
        f"e{i}" for i in range(len(doc["edges_vertices"]))
    ]
    assert doc["edges_foldAngle"][names.index("c0")] == pytest.approx(-90.0)
    for args, needle in (
        (["--crease-target", "c9=-90"], "no crease named 'c9'"),
        (["--crease-target", "c0=90"], "c0 is a mountain: its target must be <= 0"),
        (["--crease-target", "c0"], "takes NAME=DEG"),
        (["--crease-target", "c0=-200"], "in [-180, 180]"),
    ):
        assert main(["angles", *base, "--fold-percent", "0.5", *args]) == 2, args
        err = capsys.readouterr().err
        assert needle in err and err.count("\n") == 1, err
    assert main(["angles", "--vertex", "90,90,90,90", "--assign", "MMMV", "--fold-percent",
                 "0.5", "--crease-target", "c0=-90"]) == 2  # fmt: skip
    assert "are compliant panels'" in capsys.readouterr().err


def test_angles_of_a_pattern_that_must_bend(capsys: pytest.CaptureFixture[str]) -> None:
    """auto on a degree-4 vertex MMMV with right angles (no rigid motion of those signs):
    compliant, said so; it folds its one straight line of mountains (c0, c2) with their rest
    angles and keeps the crossing pair (c1 M, c3 V) next to flat, straining to do so: half
    the fold."""
    args = ["angles", "--vertex", "90,90,90,90", "--assign", "MMMV", "--panels", "auto"]
    assert main([*args, "--fold-percent", "0.3,0.6", "--json"]) == 0
    out = capsys.readouterr()
    res = json.loads(out.out)
    assert "panels auto -> compliant" not in out.err  # --json keeps stderr quiet
    a, b = res["states"]
    assert a["solved"] and b["solved"] and b["max_strain"] > a["max_strain"] > 1e-5
    cr = b["creases"]
    assert cr["c0"]["fold_angle_deg"] == pytest.approx(-0.6 * 180, abs=0.5)
    assert abs(cr["c1"]["fold_angle_deg"]) < 1 and abs(cr["c3"]["fold_angle_deg"]) < 1
    assert b["fold_reached"] == pytest.approx(0.5 * 0.6, abs=0.01)
    assert main([*args, "--fold-percent", "0.3"]) == 0
    assert "panels auto -> compliant (not rigidly foldable" in capsys.readouterr().err


def test_the_lattice_with_compliant_panels_and_the_errors(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["angles", "--plates", "9", "--pattern", "1", "--panels", "compliant",
                 "--fold-percent", "0.2", "--json"]) == 0  # fmt: skip
    st = _json(capsys)["states"][0]
    assert st["solved"] and "J-G" in st["creases"]
    for args, needle in (
        (
            ["angles", "--plates", "9", "--theta", "40", "--fold-percent", "0.2"],
            "compliant panels'",
        ),
        (["analyze", "--plates", "9", "--patterns", "all", "--panels", "compliant"], "one lattice"),
        (
            ["analyze", "--miura", "2x2", "--panels", "compliant", "--thickness", "0"],
            "thickness > 0",
        ),
        (["analyze", "--miura", "2x2", "--panels", "compliant", "--fold-percent", "1.5"], "(0, 1]"),
        (["angles", "--miura", "2x2", "--panels", "compliant"], "needs --fold-percent"),
    ):
        assert main(args) == 2, args
        err = capsys.readouterr().err
        assert needle in err and err.count("\n") == 1, err
