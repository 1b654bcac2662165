"""Shared test settings: headless rendering and hypothesis's profile."""

import json
import os

# Before anything imports mujoco: render offscreen through EGL (Mesa) as the CLI does.
os.environ.setdefault("MUJOCO_GL", "egl")
# Numba's compiled kernels in the system's temp folder (shared by the workers and the CLI
# processes the tests start), not in the user's cache or the tree.
os.environ.setdefault(
    "NUMBA_CACHE_DIR", os.path.join(__import__("tempfile").gettempdir(), "origami_sim-test-numba")
)

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

settings.register_profile("ci", max_examples=60, deadline=None)
settings.load_profile("ci")

ROOT = Path(__file__).resolve().parent.parent

#: The quickest lattice run of the CLI (four plates, half a second of ramp, no video, quiet):
#: add "--out", FOLDER.
QUICK_LATTICE = ["simulate", "--plates", "4", "--no-video", "--quiet", "--duration", "0.5"]


def _tree() -> set[str]:
    """What lies in the project's top folder and in runs/ (tests write only to tmp_path)."""
    names = {p.name for p in ROOT.iterdir()}
    runs = ROOT / "runs"
    return names | ({f"runs/{p.name}" for p in runs.iterdir()} if runs.is_dir() else set())


@pytest.fixture(scope="session", autouse=True)
def _tests_write_nothing_into_the_tree() -> Iterator[None]:
    before = _tree()
    yield
    new = _tree() - before - {".pytest_cache", ".hypothesis", ".mypy_cache", ".ruff_cache"}
    assert not new, f"the tests wrote into the project's tree: {sorted(new)}"


@pytest.fixture
def same_infos() -> Callable[[dict[str, object], dict[str, object]], None]:
    """Asserts two vector envs' infos equal: keys, masks, dtypes, values."""

    def check(a: dict[str, object], b: dict[str, object]) -> None:
        """The same info keys, masks, dtypes and values (NaN equal to NaN; objects by ==)."""
        assert sorted(a) == sorted(b)
        for key in a:
            x, y = np.asarray(a[key]), np.asarray(b[key])
            assert x.dtype == y.dtype and x.shape == y.shape, key
            if x.dtype == object:
                assert x.tolist() == y.tolist(), key
            else:
                assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), key

    return check


FOLDJS = Path(os.environ.get("ORIGAMI_SIM_FOLDJS", Path.home() / ".cache/origami_sim/foldjs"))


def fold_library_frames(path: Path) -> dict:  # type: ignore[type-arg]
    """What the FOLD reference library (npm ``fold``) finds of a file's folded frames
    (tests/js/fold_frames.js: each frame's fold angles from its own coordinates against its
    edges_foldAngle, and the M/V/B counts); a pytest skip where node or the library is
    missing (.ci/run installs them)."""
    import shutil
    import subprocess

    if not (shutil.which("node") and (FOLDJS / "node_modules" / "fold").is_dir()):
        pytest.skip(f"node or the npm package fold is missing ({FOLDJS}); .ci/run installs it")
    p = subprocess.run(
        ["node", str(ROOT / "tests" / "js" / "fold_frames.js"), str(path)],
        capture_output=True, text=True, check=True,
        env={**os.environ, "NODE_PATH": str(FOLDJS / "node_modules")},
    )  # fmt: skip
    return json.loads(p.stdout)  # type: ignore[no-any-return]


def fold_library_counts(path: Path) -> list[int]:
    """What the FOLD reference library (npm ``fold``) reads of a crease pattern file: its
    faces rebuilt from the edges alone, and its mountain and valley edges (a pytest skip
    where node or the library is missing; .ci/run installs them)."""
    import shutil
    import subprocess

    if not (shutil.which("node") and (FOLDJS / "node_modules" / "fold").is_dir()):
        pytest.skip(f"node or the npm package fold is missing ({FOLDJS}); .ci/run installs it")
    js = (
        "const F=require('fold');const d=JSON.parse(require('fs').readFileSync("
        f"'{path}'));const g=F.convert.deepCopy(d);delete g.faces_vertices;"
        "F.convert.edges_vertices_to_vertices_vertices_sorted(g);"
        "F.convert.edges_vertices_to_faces_vertices_edges(g);"
        "console.log(JSON.stringify([g.faces_vertices.length,"
        "F.filter.mountainEdges(d).length,F.filter.valleyEdges(d).length]))"
    )
    res = subprocess.run(
        ["node", "-e", js], capture_output=True, text=True, check=True,
        env={**os.environ, "NODE_PATH": str(FOLDJS / "node_modules")},
    )  # fmt: skip
    return list(json.loads(res.stdout))


def native_and_sync(env_id: str, num_envs: int, **kw: object) -> tuple[object, object]:
    """The same envs twice: the package's native vector env and Gymnasium's sync vector env
    over separate envs."""
    import gymnasium as gym

    native = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **kw)
    sync = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="sync", **kw)
    return native, sync


def assert_same_rollout(
    native: object,
    sync: object,
    seed: int,
    steps: int,
    rng_seed: int = 0,
    infos: Callable[..., None] | None = None,
) -> int:
    """Reset both vector envs with ``seed`` and step both with the same uniform random
    actions: every observation, reward, termination and truncation equal bit for bit (the
    infos through ``infos``, where given). Returns how many envs were truncated."""
    a_obs, _ = native.reset(seed=seed)  # type: ignore[attr-defined]
    b_obs, _ = sync.reset(seed=seed)  # type: ignore[attr-defined]
    assert np.array_equal(a_obs, b_obs)
    rng = np.random.default_rng(rng_seed)
    shape = native.action_space.shape  # type: ignore[attr-defined]
    truncated = 0
    for _ in range(steps):
        act = rng.uniform(-1, 1, shape).astype(np.float32)
        a, b = native.step(act), sync.step(act)  # type: ignore[attr-defined]
        for x, y in zip(a[:4], b[:4], strict=True):
            assert np.array_equal(x, y)
        if infos is not None:
            infos(a[4], b[4])
        truncated += int(a[3].sum())
    return truncated


def assert_energy_derivatives(
    model: object, X: np.ndarray, rest: np.ndarray, coords: list[tuple[int, int]], h: float,
    g_rel: float, g_abs: float,
) -> np.ndarray:  # fmt: skip
    """The bar-and-hinge energy's gradient and (symmetric) Hessian at X against central
    differences of the energy and of the gradient, moving node i's coordinate c by ±h for
    each (i, c) in ``coords``; returns the dense Hessian."""
    from origami_sim.kinematics import compliant as bh

    g = bh.gradient(model, X, rest)  # type: ignore[arg-type]
    Hs = bh.hessian(model, X, rest).toarray()  # type: ignore[arg-type]
    assert np.abs(Hs - Hs.T).max() <= 1e-9 * np.abs(Hs).max()
    for i, comp in coords:
        Xp, Xm = X.copy(), X.copy()
        Xp[i, comp] += h
        Xm[i, comp] -= h
        fd_e = (bh.energy(model, Xp, rest) - bh.energy(model, Xm, rest)) / (2 * h)  # type: ignore[arg-type]
        assert g[i, comp] == pytest.approx(fd_e, rel=g_rel, abs=g_abs)
        fd_g = (bh.gradient(model, Xp, rest) - bh.gradient(model, Xm, rest)).reshape(-1) / (2 * h)  # type: ignore[arg-type]
        assert np.abs(Hs[3 * i + comp] - fd_g).max() <= 1e-5 * np.abs(fd_g).max()
    return Hs
