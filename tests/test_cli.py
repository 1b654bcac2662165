"""The origami-sim command: analyze and angles, JSON shapes, bad input."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from origami_sim.app.cli import main


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_analyze_json_nine_plate(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "analyze", "--plates", "9", "--json")
    assert code == 0
    res = json.loads(out)
    assert res["n"] == 3 and res["plates"] == 9 and res["creases"] == 9
    assert res["dof"] == {"symmetric": {"flat": 3, "folded": 1}, "free": {"flat": 3, "folded": 2}}
    pat = res["patterns"]
    assert pat["formula"] == pat["count"] == pat["enumerated"] == 4 and pat["proved"]
    assert [r["pattern"] for r in res["ranges"]] == [0, 1, 2, 3]
    for r in res["ranges"]:
        assert r["lock_deg"] is None
        assert r["interference_deg"] == pytest.approx(
            math.degrees(2 * math.atan(1 / (3 * math.sqrt(3)))), abs=1e-6
        )
    assert res["paper_jacobian"] == {
        "shape": [29, 30],
        "null_dim_folded": 1,
        "null_dim_flat": 3,
        "folded_theta_deg": 40.0,
        "rank_rtol": 1e-9,
    }


def test_analyze_text(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "analyze", "--plates", "16")
    assert code == 0
    assert "8 branches leave the flat state, proved" in out and "symmetric" in out
    assert "2^6 tent choices" in out and "enumerated at finite ε: 8" in out


def test_analyze_large_n_lists_some_ranges(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "analyze", "--plates", "64", "--patterns", "0,5", "--json")
    res = json.loads(out)
    assert code == 0 and [r["pattern"] for r in res["ranges"]] == [0, 5]
    assert res["dof"]["free"]["folded"] == 7 and "paper_jacobian" not in res


def test_angles_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys, "angles", "--plates", "9", "--pattern", "2", "--theta", "40,10", "--json"
    )
    assert code == 0
    res = json.loads(out)
    assert res["n"] == 3 and res["pattern"] == 2 and len(res["states"]) == 2
    s = res["states"][0]
    assert s["theta_deg"] == 40 and s["exists"]
    assert set(s["vertices"]) == set("ABCDEFGHIJ")
    assert s["vertices"]["B"] == [-0.5, 0.0, 0.0]
    assert set(s["creases"]) == {"B-I", "J-B", "B-H", "C-J", "E-C", "C-F", "J-H", "F-J", "J-G"}
    c = s["creases"]["J-G"]
    assert c["dihedral_deg"] == pytest.approx(180 - abs(c["fold_angle_deg"]))
    assert c["fold_angle_deg"] > 0  # pattern 2: row 1 valley


def test_angles_locked_state(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "angles", "--plates", "16", "--theta", "5", "--json")
    s = json.loads(out)["states"][0]
    assert code == 0 and s["exists"] is False and s["vertices"] is None


def test_angles_free_drive(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys,
        "angles",
        "--plates",
        "16",
        "--drive",
        "free",
        "--gaps",
        "55,52,56;58,59,57",
        "--json",
    )
    res = json.loads(out)
    assert code == 0 and len(res["states"]) == 2
    assert res["states"][0]["gaps_deg"] == pytest.approx([55, 52, 56])
    assert set(res["states"][0]["vertices"]) >= {"0.0", "4.0"}
    assert "0.1-1.0" in res["states"][0]["creases"] or "1.0-0.1" in res["states"][0]["creases"]


@pytest.mark.parametrize(
    "args,needle",
    [
        (["analyze", "--plates", "0"], "perfect square"),
        (["analyze", "--plates", "-4"], "perfect square"),
        (["analyze", "--plates", "8"], "not a perfect square"),
        (["analyze", "--plates", "2.5"], "perfect square"),
        (["analyze", "--plates", "abc"], "perfect square"),
        (["analyze", "--plates", "441"], "supported limit of 400"),
        (["analyze", "--plates", "9", "--patterns", "7"], "0..3"),
        (["angles", "--plates", "9", "--pattern", "4", "--theta", "30"], "0..3"),
        (["angles", "--plates", "9", "--theta", "61"], "[0, 60]"),
        (["angles", "--plates", "9", "--theta", "x"], "comma-separated"),
        (["angles", "--plates", "9"], "--theta"),
        (["angles", "--plates", "16", "--drive", "free", "--gaps", "40,40"], "3 value(s)"),
        (["angles", "--plates", "9", "--gaps", "40,40"], "--drive free"),
        (["simulate", "--miura", "2x2", "--compliant-model", "nodes"], "compliant panels'"),
        (["simulate", "--stiffness", "origami-simulator", "--no-video"], "compliant panels'"),
    ],
)
def test_bad_input(capsys: pytest.CaptureFixture[str], args: list[str], needle: str) -> None:
    code, out, err = run(capsys, *args)
    assert code == 2 and out == ""
    assert needle in err and err.count("\n") == 1 and err.startswith("origami-sim: error:")


def test_argparse_errors_are_one_line() -> None:
    """Unknown choices and missing arguments also exit 2 with one line, no traceback."""
    for args in (["angles", "--plates", "9", "--drive", "sideways", "--theta", "3"], ["bogus"]):
        p = subprocess.run(
            [sys.executable, "-m", "origami_sim", *args],
            capture_output=True,
            text=True,
            check=False,
        )
        assert p.returncode == 2 and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr
        assert "symmetric" in p.stderr or "analyze" in p.stderr


@pytest.mark.parametrize(
    "args,needle",
    [
        (["angles", "--plates", "9", "--theta", "50,,40"], "no empty entry"),
        (["angles", "--plates", "9", "--theta", ","], "no empty entry"),
        (["angles", "--plates", "1_6", "--theta", "50"], "perfect square"),
        (["angles", "--plates", "٩", "--theta", "50"], "perfect square"),
        (["analyze", "--plates", "9", "--patterns", "1,1,1"], "more than once"),
        (["analyze", "--plates", "9", "--patterns", "١"], "comma-separated integers"),
        (["analyze", "--plates", "9", "--thickness", "-1"], "thickness must be in"),
    ],
)
def test_lenient_input_is_refused(
    capsys: pytest.CaptureFixture[str], args: list[str], needle: str
) -> None:
    assert main(args) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1, err


def test_help_says_each_default_once(capsys: pytest.CaptureFixture[str]) -> None:
    for cmd in ("simulate", "analyze", "angles"):
        with pytest.raises(SystemExit):
            main([cmd, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        assert "(default: None)" not in text and "(default: False)" not in text
        for opt_help in text.split(" --")[1:]:
            assert opt_help.count("default") <= 1, opt_help
    with pytest.raises(SystemExit):
        main(["angles", "--help"])
    assert "symmetric: one angle" in capsys.readouterr().out  # --drive has help


def test_plate_rule_is_one_message(capsys: pytest.CaptureFixture[str]) -> None:
    """simulate lists the counts it accepts, and the one it refuses is not among them."""
    assert main(["simulate", "--plates", "10"]) == 2
    err = capsys.readouterr().err
    assert "4, 9, 16, ..., 400" in err and " 1, " not in err
    assert main(["simulate", "--plates", "1"]) == 2
    err = capsys.readouterr().err
    assert "4, 9, 16, ..., 400" in err and "1 has no drive" in err


def test_analyze_includes_the_crease_limit(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "--plates", "9", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    r0 = res["ranges"][0]
    assert r0["end_reason"] == "crease limit" and r0["crease_limit_crease"] == "J-G"
    assert r0["end_deg"] == pytest.approx(25.987, abs=1e-3)
    assert res["fold_limit_deg"] == pytest.approx(168.579, abs=1e-3)
    assert main(["analyze", "--plates", "9", "--json", "--thickness", "0"]) == 0
    ideal = json.loads(capsys.readouterr().out)["ranges"][0]
    assert ideal["end_reason"] == "vertices" and ideal["end_deg"] == pytest.approx(21.787, abs=1e-3)


def test_a_closed_pipe_is_not_a_traceback() -> None:
    """`origami-sim angles ... | head -1`: the reader leaves after one line of ~200 KB of
    output (more than a pipe holds); no traceback on stderr."""
    import subprocess
    import sys

    p = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "origami_sim",
            "angles",
            "--miura",
            "20x20",
            "--at",
            ",".join(["0.2"] * 12),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert p.stdout is not None and p.stderr is not None
    with p.stdout, p.stderr:
        p.stdout.readline()
        p.stdout.close()  # the reader goes away after one line
        err = p.stderr.read().decode()
        p.wait(timeout=120)
    assert "Traceback" not in err and "BrokenPipeError" not in err


def test_simulate_takes_integrator_and_servo_options(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """--integrator, --servo-hz and --servo-damping reach the model (sweeps vary them too)."""
    import mujoco

    out = tmp_path / "run"
    args = ["simulate", "--plates", "4", "--no-video", "--quiet", "--duration", "0.5"]
    code, _, _ = run(
        capsys, *args, "--integrator", "implicitfast", "--servo-hz", "20", "--out", str(out)
    )
    assert code in (0, 1)  # the fold ran (its cross-check is not what this tests)
    model = mujoco.MjModel.from_xml_path(str(out / "model.xml"))
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    code, _, err = run(capsys, *args, "--servo-damping", "0", "--out", str(tmp_path / "bad"))
    assert code == 2 and "servo_damping must be in [0.01, 100]" in err
    assert not (tmp_path / "bad").exists()
