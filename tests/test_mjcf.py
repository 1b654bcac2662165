"""The MjSpec builder on the n² lattice's sheet (the one builder, ``from_lattice`` is its
description): structure, joint conventions, home keyframe, validation."""

import math

import mujoco
import numpy as np
import pytest

from origami_sim import OrigamiError, lattice
from origami_sim.angles import max_angle_dist
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.reference import ClosedFormReference
from origami_sim.model.description import from_lattice
from origami_sim.model.mjcf import (
    Physical,
    compile_model,
    holding_torque,
    sheet_basis,
    sheet_qpos,
)
from origami_sim.patterns import names
from origami_sim.sim.plates import PlateProbe


def _probe(model, layout, desc, n):  # type: ignore[no-untyped-def]
    """The lattice's plate probe on the model (plate side 0.1 m, the default)."""
    return PlateProbe(
        model, layout, lattice(n).crease_pattern, lattice(n).pivot_table, 0.1, desc.unit
    )


def _pose(model, layout, desc, n, pattern, gaps):  # type: ignore[no-untyped-def]
    """qpos for the closed-form state at ``gaps``: creases = fold angles, pivots = the gaps'
    closings (placed by the kinematics)."""
    st = forward(n, pattern, gaps, "free")
    return sheet_qpos(model, layout, st.fold[0], desc.mechanism.rigid)


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
@pytest.mark.parametrize("drive", ["symmetric", "free"])
def test_structure(n: int, drive: str) -> None:
    desc = from_lattice(n, 0, drive)  # type: ignore[arg-type]
    _, model, layout = compile_model(desc)
    cp = lattice(n).crease_pattern
    assert model.nbody == cp.n_faces + 1
    loops = cp.n_creases + (n - 1) - (cp.n_faces - 1)
    assert len(layout.loop_creases) == loops
    assert not layout.carriers  # the bases hang on their pivots' hinges
    assert model.njnt == cp.n_faces - 1
    couplings = (n - 2) if drive == "symmetric" else 0
    assert model.neq == 2 * loops + couplings
    assert model.nu == (1 if drive == "symmetric" else n - 1)
    assert model.nsensor == model.njnt
    for cam in ("overview", "top"):
        assert model.camera(cam).id >= 0
    assert model.key(names.HOME_KEY).id == 0
    assert model.nlight >= 1


@pytest.mark.parametrize("n,pattern", [(2, 1), (3, 0), (3, 2), (4, 5), (5, 9), (6, 20)])
def test_joint_conventions_close_every_loop(n: int, pattern: int) -> None:
    """Crease joints are FOLD fold angles and pivots are the gaps' closings: the closed-form
    state then closes every loop of the model exactly (any sign or axis slip would open them)."""
    desc = from_lattice(n, pattern)
    _, model, layout = compile_model(desc)
    probe = _probe(model, layout, desc, n)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(n)
    for _ in range(3):
        gaps = np.full(n - 1, math.radians(59.5)) - rng.uniform(0, 0.01, n - 1)
        data.qpos[:] = _pose(model, layout, desc, n, pattern, gaps)
        mujoco.mj_forward(model, data)
        fold, g, loop = probe.measure(data.xpos[probe.body_ids], data.xmat[probe.body_ids])
        assert loop < 1e-12
        assert np.abs(g - gaps).max() < 1e-12
        assert max_angle_dist(fold, forward(n, pattern, gaps, "free").fold[0]) < 1e-12
        assert data.ncon == 0


def test_home_keyframe_is_on_the_branch() -> None:
    for n, p in [(2, 0), (3, 3), (4, 6), (7, 33)]:
        desc = from_lattice(n, p)
        _, model, layout = compile_model(desc)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        mujoco.mj_forward(model, data)
        probe = _probe(model, layout, desc, n)
        fold, gaps, loop = probe.measure(data.xpos[probe.body_ids], data.xmat[probe.body_ids])
        assert loop < 1e-12 and data.ncon == 0
        assert np.array_equal(np.sign(fold), lattice(n).mv_assignment(p))
        home_gaps = ClosedFormReference(desc.mechanism.rigid).gaps(desc.home_fold)
        assert np.allclose(gaps, home_gaps, atol=1e-12)
        closing = math.pi / 3 - home_gaps[: model.nu]  # the servos' coordinates
        qadr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        assert np.allclose(data.qpos[qadr], closing)
        # The control holds the pose against gravity: holding torque / kp on top of it.
        kp = model.actuator_gainprm[:, 0]
        joints = [model.joint(j).name for j in model.actuator_trnid[:, 0]]
        basis = sheet_basis(model, layout, desc, desc.home_fold)
        torque = holding_torque(model, data.qpos.copy(), joints, basis)
        assert np.allclose(data.ctrl, closing + torque / kp, atol=1e-12)


def test_vertex_sharing_plates_never_collide() -> None:
    desc = from_lattice(3, 0)
    spec, model, layout = compile_model(desc)
    excluded = {(model.body(e.bodyname1).id, model.body(e.bodyname2).id) for e in spec.excludes}
    faces = lattice(3).plates
    body = [model.body(b).id for b in layout.bodies]
    for i in range(9):
        for j in range(i + 1, 9):
            shares = bool(set(faces[i]) & set(faces[j]))
            pair = (body[i], body[j])
            assert (pair in excluded or pair[::-1] in excluded) == shares


def _clip(poly: list[np.ndarray], a: np.ndarray, b: np.ndarray, d: float) -> list[np.ndarray]:
    """Sutherland-Hodgman: keep the part of polygon ``poly`` (2D) at least ``d`` left of the
    line a -> b."""
    e = (b - a) / np.linalg.norm(b - a)
    nrm = np.array([-e[1], e[0]])

    def side(p: np.ndarray) -> float:
        return float((p - a) @ nrm - d)

    out: list[np.ndarray] = []
    for i, p in enumerate(poly):
        q = poly[(i + 1) % len(poly)]
        sp, sq = side(p), side(q)
        if sp >= 0:
            out.append(p)
        if sp * sq < 0:
            out.append(p + (q - p) * sp / (sp - sq))
    return out


def _area(poly: list[np.ndarray]) -> float:
    x = np.array([p[0] for p in poly])
    y = np.array([p[1] for p in poly])
    return 0.5 * abs(float(x @ np.roll(y, -1) - y @ np.roll(x, -1)))


def test_mass_from_density_of_the_bevelled_plates() -> None:
    """Each plate's mass is density x the volume of its bevelled solid, computed here
    independently: each half is a prismatoid between the mid-plane triangle and the top face
    (the triangle with its crease edges moved in by w), V = h/6 (A0 + 4 A(w/2) + A(w))."""
    side, t, w, rho = 0.2, 0.004, 0.02, 500.0
    phys = Physical(side=side, thickness=t, density=rho, bevel=w)
    desc = from_lattice(2, 0, fold_limit=phys.fold_limit)
    _, model, layout = compile_model(desc, phys)
    cp = lattice(2).crease_pattern
    creases = {frozenset(c) for c in cp.creases.tolist()}
    for f, tri in enumerate(cp.faces.tolist()):
        P = [cp.vertices[v, :2] * side for v in tri]

        def inset(d: float, tri: list[int] = tri, P: list[np.ndarray] = P) -> float:
            poly = list(P)
            for i in range(3):
                if frozenset((tri[i], tri[(i + 1) % 3])) in creases:
                    poly = _clip(poly, P[i], P[(i + 1) % 3], d)
            return _area(poly)

        half = (t / 2) / 6 * (inset(0) + 4 * inset(w / 2) + inset(w))
        body = model.body(layout.bodies[f]).id
        # MuJoCo stores mesh vertices in float32: ~1e-7 relative.
        assert model.body_mass[body] == pytest.approx(2 * half * rho, rel=1e-6)
    plate = math.sqrt(3) / 4 * side**2 * t * rho
    assert model.body_mass[1:].sum() < 4 * plate  # the bevels took material away


def test_tree_creases_are_limited_to_the_fold_limit() -> None:
    phys = Physical(thickness=0.004, bevel=0.01)
    desc = from_lattice(3, 0, fold_limit=phys.fold_limit)
    _, model, layout = compile_model(desc, phys)
    assert layout.tree_creases
    for jn in layout.tree_creases.values():
        j = model.joint(jn)
        assert j.limited[0] == 1
        assert j.range == pytest.approx([-phys.fold_limit, phys.fold_limit], abs=1e-12)
    assert phys.fold_limit == pytest.approx(math.pi - 2 * math.atan(0.004 / 0.02), abs=1e-12)


@pytest.mark.parametrize("n,pattern", [(2, 0), (3, 0), (4, 0), (6, 0)])
def test_cameras_frame_the_whole_motion(n: int, pattern: int) -> None:
    """Every vertex of every state of the motion projects inside each camera's frame, and the
    motion's extent fills most of it (>= 80 % of the width or of the height)."""
    desc = from_lattice(n, pattern)
    _, model, _ = compile_model(desc)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    pts = np.vstack([desc.motion.reshape(-1, 3), desc.vertices]) * 0.1
    for cam in names.CAMERAS:
        c = model.camera(cam).id
        R = data.cam_xmat[c].reshape(3, 3)  # columns: camera x, y, -view
        rel = (pts - data.cam_xpos[c]) @ R
        depth = -rel[:, 2]
        assert (depth > 0).all()
        ty = math.tan(math.radians(model.cam_fovy[c]) / 2)
        u = rel[:, 0] / depth / (ty * 4 / 3)
        v = rel[:, 1] / depth / ty
        assert np.abs(u).max() <= 1.0 and np.abs(v).max() <= 1.0, cam
        assert max(np.ptp(u), np.ptp(v)) >= 1.6, cam


@pytest.mark.parametrize(
    "kw,needle",
    [
        ({"thickness": 0.0}, "thickness must be in"),
        ({"thickness": -1.0}, "thickness must be in"),
        ({"density": 0.0}, "density must be in"),
        ({"density": 1e-30}, r"density must be in \[1, 25000\]"),
        ({"side": -0.1}, "side must be in"),
        ({"side": 1e-9, "thickness": 1e-12}, r"side must be in \[0.001, 10\] m"),
        ({"side": 1e-4, "thickness": 1e-6}, "side must be in"),
        ({"side": True}, "side must be a number"),
        ({"timestep": 0.0}, "timestep must be in"),
        ({"timestep": float("nan")}, "timestep must be a number"),
        ({"thickness": 0.06}, r"thickness must be in \[1e-05, 0.02\] m for a 0.1 m side"),
        ({"bevel": 0.05}, "bevel must be in"),
        ({"servo_hz": -1.0}, "servo_hz must be in"),
        ({"servo_hz": float("nan")}, "servo_hz must be a number"),
        ({"gravity": 1}, "gravity must be True or False"),
        ({"integrator": "leapfrog"}, "rk4"),
    ],
)
def test_bad_physical(kw: dict[str, object], needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        Physical(**kw)  # type: ignore[arg-type]


def test_integrator_defaults_by_sheet_size() -> None:
    """RK4 up to 144 plates, semi-implicit Euler above (with the 0.1 ms step: as tight and
    ~3x faster, see mjcf.default_integrator); a chosen one is kept; the model carries it."""
    assert Physical().resolve(144).integrator == "rk4"
    assert Physical().resolve(145).integrator == "euler"
    assert Physical(integrator="implicitfast").resolve(400).integrator == "implicitfast"
    with pytest.raises(OrigamiError, match="not resolved"):
        _ = Physical().mj_integrator
    _, model, _ = compile_model(from_lattice(13, 0))
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    _, model, _ = compile_model(from_lattice(3, 0))
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4


def test_the_equality_null_space_of_a_large_lattice_is_its_dof() -> None:
    """n = 20, pattern 0, symmetric drive, at home 0.05° from flat: one motion, though the
    equality Jacobian's next singular values are only 3e-10 and 4e-10 of its largest (a
    relative rank tolerance of 1e-9 took them for motions: three)."""
    from origami_sim.model.mjcf.queries import _null_space

    _, model, _ = compile_model(from_lattice(20, 0))
    _, N = _null_space(model, model.key_qpos[0].copy())
    assert N.shape == (model.nv, 1)


@pytest.mark.parametrize("case", ["nine plates", "n = 5 without gravity", "miura 3x3"])
def test_one_compile_gives_the_model_its_spec_compiles_to(case: str) -> None:
    """compile_model compiles once and writes the servo gains and the home keyframe into the
    compiled model as into the spec: every array of MjModel, its options and statistics equal
    those of compiling the returned spec again (a lattice with and without gravity, a crease
    pattern, whose gains count the hinges' damping)."""
    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.model.description import from_sheet
    from origami_sim.patterns.generators import miura

    if case == "nine plates":
        spec, model, _ = compile_model(from_lattice(3, 0))
    elif case == "n = 5 without gravity":
        spec, model, _ = compile_model(from_lattice(5, 7), Physical(gravity=False))
    else:
        spec, model, _ = compile_model(from_sheet(SheetMechanism.build(miura(3, 3))))
    again = spec.compile()

    def arrays(obj: object) -> dict[str, np.ndarray]:
        out = {}
        for name in dir(obj):
            if not name.startswith("_"):
                value = getattr(obj, name)
                if isinstance(value, np.ndarray | float | int) and not isinstance(value, bool):
                    out[name] = np.asarray(value)
        return out

    for part in (lambda m: m, lambda m: m.opt, lambda m: m.stat):
        a, b = arrays(part(model)), arrays(part(again))
        assert a.keys() == b.keys() and len(a) >= 5
        differ = [k for k in a if not np.array_equal(a[k], b[k], equal_nan=True)]
        assert not differ, differ
    # The gains are the inertia rule's, not the builder's placeholder kp = 1, kv = 0.
    assert model.nkey == 1 and not np.any(model.actuator_gainprm[:, 0] == 1.0)
