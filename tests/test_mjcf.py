"""The MjSpec builder: structure, joint conventions, home keyframe, validation."""

import math

import mujoco
import numpy as np
import pytest

from origami_sim import OrigamiError, lattice, names
from origami_sim.description import from_lattice
from origami_sim.kinematics.forward import forward
from origami_sim.mjcf import Physical, compile_model
from origami_sim.sim import Probe


def _pose(model, layout, n, pattern, gaps):  # type: ignore[no-untyped-def]
    """qpos for the closed-form state at ``gaps``: creases = fold angles, pivots = gaps."""
    st = forward(n, pattern, gaps, "free")
    q = model.qpos0.copy()
    for c, jn in layout.tree_creases.items():
        q[model.joint(jn).qposadr[0]] = st.fold[0, c]
    for k, jn in enumerate(layout.pivot_joints):
        q[model.joint(jn).qposadr[0]] = gaps[k]
    if layout.gauge_joint:
        k = n // 2 - 1
        q[model.joint(layout.gauge_joint).qposadr[0]] = gaps[k] / 2
    return q


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
@pytest.mark.parametrize("drive", ["symmetric", "free"])
def test_structure(n: int, drive: str) -> None:
    desc = from_lattice(n, 0, drive)  # type: ignore[arg-type]
    _, model, layout = compile_model(desc)
    cp = lattice(n).crease_pattern
    assert model.nbody == cp.n_faces + 1
    loops = cp.n_creases + (n - 1) - (cp.n_faces - 1)
    assert len(layout.loop_creases) == loops
    n_gauge = 0 if n % 2 else 1
    assert model.njnt == cp.n_faces - 1 + n_gauge
    couplings = (n - 2) if drive == "symmetric" else 0
    assert model.neq == 2 * loops + couplings + n_gauge
    assert model.nu == (1 if drive == "symmetric" else n - 1)
    assert model.nsensor == model.njnt
    for cam in ("overview", "top"):
        assert model.camera(cam).id >= 0
    assert model.key(names.HOME_KEY).id == 0
    assert model.nlight >= 1


@pytest.mark.parametrize("n,pattern", [(2, 1), (3, 0), (3, 2), (4, 5), (5, 9), (6, 20)])
def test_joint_conventions_close_every_loop(n: int, pattern: int) -> None:
    """Crease joints are FOLD fold angles and pivots are gaps: the closed-form state then closes
    every loop of the model exactly (any sign or axis slip would open them)."""
    desc = from_lattice(n, pattern)
    _, model, layout = compile_model(desc)
    probe = Probe(model, desc, layout, 0.1)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(n)
    for _ in range(3):
        gaps = np.full(n - 1, math.radians(59.5)) - rng.uniform(0, 0.01, n - 1)
        data.qpos[:] = _pose(model, layout, n, pattern, gaps)
        mujoco.mj_forward(model, data)
        fold, g, loop = probe.measure(data.xpos[probe.body_ids], data.xmat[probe.body_ids])
        assert loop < 1e-12
        assert np.abs(g - gaps).max() < 1e-12
        assert np.abs(fold - forward(n, pattern, gaps, "free").fold[0]).max() < 1e-12
        assert data.ncon == 0


def test_home_keyframe_is_on_the_branch() -> None:
    for n, p in [(2, 0), (3, 3), (4, 6), (7, 33)]:
        desc = from_lattice(n, p)
        _, model, layout = compile_model(desc)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        mujoco.mj_forward(model, data)
        probe = Probe(model, desc, layout, 0.1)
        fold, _, loop = probe.measure(data.xpos[probe.body_ids], data.xmat[probe.body_ids])
        assert loop < 1e-12 and data.ncon == 0
        assert np.array_equal(np.sign(fold), lattice(n).mv_assignment(p))
        assert np.allclose(data.ctrl, desc.home_gaps[: model.nu])


def test_vertex_sharing_plates_never_collide() -> None:
    desc = from_lattice(3, 0)
    spec, model, _ = compile_model(desc)
    excluded = {(model.body(e.bodyname1).id, model.body(e.bodyname2).id) for e in spec.excludes}
    faces = lattice(3).plates
    body = [model.body(names.body(p)).id for p in lattice(3).crease_pattern.face_names]
    for i in range(9):
        for j in range(i + 1, 9):
            shares = bool(set(faces[i]) & set(faces[j]))
            pair = (body[i], body[j])
            assert (pair in excluded or pair[::-1] in excluded) == shares


def test_mass_from_density() -> None:
    phys = Physical(side=0.2, thickness=0.004, density=500.0)
    _, model, _ = compile_model(from_lattice(2, 0), phys)
    plate = math.sqrt(3) / 4 * 0.2**2 * 0.004 * 500.0
    assert model.body_mass[1:].sum() == pytest.approx(4 * plate, rel=1e-6)


@pytest.mark.parametrize(
    "kw,needle",
    [
        ({"thickness": 0.0}, "thickness"),
        ({"thickness": -1.0}, "thickness"),
        ({"density": 0.0}, "density"),
        ({"side": -0.1}, "side"),
        ({"timestep": 0.0}, "timestep"),
        ({"timestep": float("nan")}, "timestep"),
        ({"thickness": 0.06}, "half the plate side"),
        ({"integrator": "leapfrog"}, "rk4"),
    ],
)
def test_bad_physical(kw: dict[str, object], needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        Physical(**kw)  # type: ignore[arg-type]
