"""Sweeps: parsing, bad specs, failing points as rows, interruption and resume, and the same
rows on the local pool and on a local Ray instance."""

import csv
import importlib.util
import json
from pathlib import Path
from typing import Any

import pytest

from origami_sim import OrigamiError
from origami_sim.app.cli import main
from origami_sim.app.sweep import (
    TIMING_COLUMNS,
    LocalPool,
    SweepSpec,
    parse_values,
    point_key,
    run_sweep,
)

FAST = {"duration": 0.3}


def _rows(path: Path) -> list[dict[str, str]]:
    with (path / "results.csv").open(newline="") as fh:
        return list(csv.DictReader(fh))


def _comparable(rows: list[dict[str, str]]) -> list[dict[str, str]]:
    return [{k: v for k, v in r.items() if k not in (*TIMING_COLUMNS, "folder")} for r in rows]


def test_values() -> None:
    assert parse_values("plates", "4,9,16") == [4, 9, 16]
    assert parse_values("thickness", "0.001:0.003:3") == pytest.approx([0.001, 0.002, 0.003])
    assert parse_values("seed", "0:3:4") == [0, 1, 2, 3]
    assert parse_values("gravity", "true,false") == [True, False]
    assert parse_values("drive", "symmetric,free") == ["symmetric", "free"]


@pytest.mark.parametrize(
    "name,text,needle",
    [
        ("plates", "4,,9", "comma-separated"),
        ("plates", "x", "integers"),
        ("thickness", "1:2", "start:stop:count"),
        ("thickness", "a:b:3", "not numbers"),
        ("thickness", "0:1:0", "count >= 1"),
        ("thickness", "nan", "finite"),
        ("plates", "4,4", "more than once"),
        ("colour", "red", "cannot sweep"),
        ("drive", "a:b:2", "start:stop:count"),
    ],
)
def test_bad_values(name: str, text: str, needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        parse_values(name, text)


def test_bad_specs_are_one_line_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for args, needle in (
        (["--plates", "4"], "nothing to sweep"),
        (["--plates", "4,9", "--jobs", "0"], "--jobs"),
        (["--plates", "4,,9"], "comma-separated"),
        (["--config", str(tmp_path / "missing.toml")], "cannot read"),
        (["--plates", "4,9", "--no-video", "--video", "true"], "contradict"),
        (["--plates", "4,9", "--no-gravity", "--gravity", "true,false"], "contradict"),
    ):
        code = main(["sweep", "--out", str(tmp_path / "s"), "--quiet", *args])
        err = capsys.readouterr().err
        assert code == 2 and needle in err and err.count("\n") == 1, err


def test_toml_config(tmp_path: Path) -> None:
    cfg = tmp_path / "s.toml"
    cfg.write_text(
        'samples = 3\n[sweep]\nplates = [4, 9]\nthickness = "0.001:0.002:2"\n'
        "[fixed]\nduration = 0.3\n"
    )
    spec = SweepSpec.from_toml(cfg)
    pts = spec.points()
    assert len(pts) == 3 and all(p["duration"] == 0.3 for p in pts)
    cfg.write_text("[sweep]\nplates = [4, 9]\n[extra]\n")
    with pytest.raises(OrigamiError, match="unknown table"):
        SweepSpec.from_toml(cfg)


def test_a_failing_point_is_a_row_and_the_sweep_goes_on(tmp_path: Path) -> None:
    """Pattern 2 does not exist for 4 plates: that point is an 'invalid' row with the reason;
    the other points run."""
    spec = SweepSpec({"plates": [4, 9], "pattern": [0, 2]}, FAST)
    rows = run_sweep(spec, tmp_path / "s", jobs=2, stream=None)
    by = {(int(r["plates"]), int(r["pattern"])): r for r in rows}
    assert by[(4, 2)]["status"] == "invalid" and "0..1" in by[(4, 2)]["reason"]
    assert all(by[k]["status"] == "passed" for k in ((4, 0), (9, 0), (9, 2)))
    assert (tmp_path / "s" / "summary.png").is_file()
    table = _rows(tmp_path / "s")
    assert [r["key"] for r in table] == [point_key(i, p) for i, p in enumerate(spec.points())]
    for r in table:
        if r["status"] == "passed":
            assert (Path(r["folder"]) / "summary.json").is_file()


class _Interrupting(LocalPool):
    """The local pool, interrupted (as by Ctrl-C) after the first finished point."""

    def run(self, todo: list[tuple[int, dict[str, Any], str]]):  # type: ignore[no-untyped-def]
        for k, item in enumerate(super().run(todo)):
            if k == 1:
                raise KeyboardInterrupt
            yield item


def test_interrupt_keeps_finished_rows_and_resume_does_the_rest(tmp_path: Path) -> None:
    spec = SweepSpec({"plates": [4, 9], "seed": [0, 1]}, FAST)
    out = tmp_path / "s"
    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, stream=None, engine_factory=lambda: _Interrupting(1))
    first = _rows(out)
    assert len(first) == 1 and first[0]["status"] == "passed"
    assert (Path(first[0]["folder"]) / "summary.json").is_file()
    with pytest.raises(OrigamiError, match="--resume"):
        run_sweep(spec, out, stream=None)
    rows = run_sweep(spec, out, resume=True, stream=None)
    assert len(rows) == 4, rows
    assert all(r["status"] == "passed" for r in rows), [(r["status"], r["reason"]) for r in rows]
    again = _rows(out)
    # The finished point was not run again: its row (wall time included) is unchanged.
    assert [r for r in again if r["key"] == first[0]["key"]] == first


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")
def test_local_pool_and_ray_give_the_same_rows(tmp_path: Path) -> None:
    import ray

    spec = SweepSpec({"plates": [4, 9], "thickness": [0.003]}, FAST)
    local = run_sweep(spec, tmp_path / "local", jobs=2, stream=None)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        remote = run_sweep(spec, tmp_path / "ray", ray="auto", stream=None)
    finally:
        ray.shutdown()
    assert all(r["status"] == "passed" for r in local + remote)
    assert _comparable(_rows(tmp_path / "local")) == _comparable(_rows(tmp_path / "ray"))


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")
def test_a_sweep_on_a_head_started_with_ray_start(tmp_path: Path) -> None:
    """The README's cluster route as a user takes it: a head from ``ray start`` (which Ray
    >= 2.52 refuses without an auth token: RAY_AUTH_TOKEN here, as on every node), then
    ``origami-sim sweep --ray ADDRESS`` in its own process (a driver caches its token, so not
    in this one, where another test may have started Ray); on the loopback address only."""
    import os
    import secrets
    import shutil
    import signal
    import socket
    import subprocess
    import sys
    import tempfile
    import time

    ray_cli = shutil.which("ray", path=str(Path(sys.executable).parent))
    if ray_cli is None:
        pytest.skip("the ray command is not installed beside this Python")
    env = {**os.environ, "RAY_AUTH_TOKEN": secrets.token_hex(32)}
    port = _free_port()
    # Ray's socket paths must stay under 107 bytes: a short temporary folder, not tmp_path.
    tmp = tempfile.TemporaryDirectory(prefix="osray")
    log = (tmp_path / "head.log").open("w")
    head = subprocess.Popen(
        [ray_cli, "start", "--head", "--block", f"--port={port}", "--num-cpus=2",
         "--node-ip-address=127.0.0.1", "--include-dashboard=false", "--disable-usage-stats",
         f"--temp-dir={tmp.name}"],
        stdout=log, stderr=subprocess.STDOUT, env=env,
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and head.poll() is None:
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.5)
        assert head.poll() is None, (tmp_path / "head.log").read_text()[-2000:]
        out = tmp_path / "s"
        run = subprocess.run(
            [sys.executable, "-m", "origami_sim", "sweep", "--plates", "4,9", "--duration",
             "0.3", "--ray", f"127.0.0.1:{port}", "--no-video", "--quiet", "--out", str(out)],
            env=env, capture_output=True, text=True, timeout=300,
        )  # fmt: skip
        assert run.returncode == 0, run.stderr[-2000:]
        assert [r["status"] for r in _rows(out)] == ["passed", "passed"]
    finally:
        head.send_signal(signal.SIGTERM)
        try:
            head.wait(timeout=60)
        except subprocess.TimeoutExpired:
            head.kill()
            head.wait()
        log.close()
        tmp.cleanup()


def test_a_sweep_point_may_be_a_fold_file(tmp_path: Path) -> None:
    from origami_sim.app.sweep import parse_values, run_point
    from origami_sim.patterns.generators import miura

    a, b = tmp_path / "a.fold", tmp_path / "b.fold"
    miura(2, 2).write(a)
    miura(2, 2, angle=70.0).write(b)
    out = tmp_path / "sweep"
    # simulate's switches are taken as they are typed there.
    argv = ["sweep", "--fold", f"{a},{b}", "--no-video", "--no-gravity", "--quiet", "--out"]
    code = main([*argv, str(out)])
    assert code == 0
    with (out / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [r["status"] for r in rows] == ["passed", "passed"]
    assert {Path(r["fold"]).name for r in rows} == {"a.fold", "b.fold"}
    assert all(r["gravity"] == "False" and r["video"] == "False" for r in rows), rows[0]
    assert all(float(r["max_fold_angle_error_deg"]) < 0.01 for r in rows)
    bad = run_point({"fold": str(a), "pattern": 1}, str(tmp_path / "bad"))
    assert bad["status"] == "invalid" and "pattern do not apply" in bad["reason"]
    with pytest.raises(OrigamiError, match="no such file"):
        parse_values("fold", str(tmp_path / "missing.fold"))


def test_a_crease_pattern_point_takes_the_physics_options(tmp_path: Path) -> None:
    """Integrator and servo settings apply to a crease pattern as to the lattice: the point's
    own model carries them."""
    import mujoco

    from origami_sim.app.sweep import run_point
    from origami_sim.patterns.generators import miura

    a = tmp_path / "a.fold"
    miura(2, 2).write(a)
    rows = {}
    for hz in (5.0, 20.0):
        folder = tmp_path / f"hz{hz:g}"
        rows[hz] = run_point(
            {"fold": str(a), "integrator": "implicitfast", "servo_hz": hz}, str(folder)
        )
        assert rows[hz]["status"] == "passed", rows[hz]["reason"]
        model = mujoco.MjModel.from_xml_path(str(folder / "model.xml"))
        assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        rows[hz]["kp"] = float(model.actuator_gainprm[0, 0])
    # The point's model has the gains compile_model gives at that servo frequency (to the 7
    # significant digits model.xml keeps), and a faster servo is a stiffer one.
    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.model.description import from_sheet
    from origami_sim.model.mjcf import Physical, compile_model
    from origami_sim.patterns.sheet import read_fold

    for hz in (5.0, 20.0):
        phys = Physical(integrator="implicitfast", servo_hz=hz)
        mech = SheetMechanism.build(read_fold(a), fold_limit=phys.fold_limit)
        _, model, _ = compile_model(from_sheet(mech), phys)
        assert rows[hz]["kp"] == pytest.approx(float(model.actuator_gainprm[0, 0]), rel=1e-5)
    assert rows[20.0]["kp"] > 2 * rows[5.0]["kp"]


def test_a_sweep_over_panels(tmp_path: Path) -> None:
    """panels is a sweep parameter: rigid and compliant rows of one pattern in one table with
    the same columns (strain and fold reached where they apply); a lattice point refuses it."""
    out = tmp_path / "s"
    code = main(["sweep", "--miura", "2x2", "--panels", "rigid,compliant", "--fold-percent", "0.3",
                 "--fold-steps", "3", "--no-video", "--quiet", "--out", str(out)])  # fmt: skip
    assert code == 0
    rows = {r["panels"]: r for r in _rows(out)}
    assert set(rows) == {"rigid", "compliant"}, rows
    assert rows["rigid"]["status"] == "invalid" and "fold_percent" in rows["rigid"]["reason"]
    c = rows["compliant"]
    assert c["status"] == "passed" and float(c["max_strain"]) < 1e-5
    assert 0.2 < float(c["fold_reached"]) < 0.4 and float(c["max_fold_angle_error_deg"]) < 0.1
    assert 0 <= float(c["mean_strain"]) <= float(c["max_strain"]) and c["contacts"] == "0"
    assert "fold_steps" in rows["rigid"]["reason"]  # the rigid row names both options
    with (Path(c["folder"]) / "angles.csv").open() as f:
        percents = [float(r["fold_percent"]) for r in csv.DictReader(f)]
    assert percents == pytest.approx([0.1, 0.2, 0.3])  # --fold-steps 3 reached the job
    from origami_sim.app.sweep import run_point

    bad = run_point({"plates": 4, "panels": "compliant"}, str(tmp_path / "bad"))
    assert bad["status"] == "invalid" and "crease pattern's" in bad["reason"]


def test_a_sweep_over_the_compliant_model(tmp_path: Path) -> None:
    """compliant_model and stiffness are sweep parameters of compliant points (the node
    model, Origami Simulator's units: checked against the reference as it is); a rigid point
    refuses them by name."""
    from origami_sim.app.sweep import run_point

    row = run_point(
        {"miura": "2x2", "panels": "compliant", "compliant_model": "nodes",
         "stiffness": "origami-simulator", "fold_percent": 0.4, "fold_steps": 2},
        str(tmp_path / "n"),
    )  # fmt: skip
    assert row["status"] == "passed", row["reason"]
    assert float(row["max_fold_angle_error_deg"]) < 0.01 and 0.3 < row["fold_reached"] < 0.5
    summary = json.loads((tmp_path / "n" / "summary.json").read_text())
    assert summary["compliant_model"] == "nodes"
    rigid = run_point({"miura": "2x2", "compliant_model": "nodes"}, str(tmp_path / "r"))
    assert rigid["status"] == "invalid" and "compliant_model" in rigid["reason"]


def test_an_auto_sweep_over_a_library_of_patterns(tmp_path: Path) -> None:
    """--panels auto over patterns of both kinds (a user's library): the rigid one runs
    rigid, its fold percent and steps ignored as simulate ignores them, the other compliant
    with them; one table."""
    import json

    from origami_sim.patterns.generators import miura, single_vertex

    files = []
    for name, sheet in (("miura", miura(2, 2)), ("mmmv", single_vertex([90, 90, 90, 90], "MMMV"))):
        f = tmp_path / f"{name}.fold"
        f.write_text(json.dumps(sheet.to_fold()))
        files.append(str(f))
    out = tmp_path / "s"
    code = main(["sweep", "--fold", ",".join(files), "--panels", "auto", "--fold-percent", "0.3",
                 "--fold-steps", "2", "--no-video", "--quiet", "--out", str(out)])  # fmt: skip
    assert code == 0
    rows = {Path(r["fold"]).stem: r for r in _rows(out)}
    assert rows["miura"]["status"] == "passed" and rows["miura"]["panels"] == "rigid"
    assert rows["mmmv"]["status"] == "passed" and rows["mmmv"]["panels"] == "compliant"
    assert 0 < float(rows["mmmv"]["fold_reached"]) < 0.4
