"""The project's own virtual environment, made on first use (shared by the entry scripts).

Needs only Python >= 3.11 with its ``venv`` module (Debian/Ubuntu: ``python3-venv``).
"""

from __future__ import annotations

import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / ".venv"
MARK = "ORIGAMI_SIM_BOOTSTRAPPED"


def venv_python() -> Path:
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def _run(*cmd: str | os.PathLike[str], quiet: bool = False) -> int:
    """Run a command; quiet: show its output only if it fails."""
    if not quiet:
        print("+", " ".join(str(c) for c in cmd), file=sys.stderr, flush=True)
        return subprocess.call([str(c) for c in cmd], cwd=ROOT)
    p = subprocess.run([str(c) for c in cmd], cwd=ROOT, capture_output=True, text=True, check=False)
    if p.returncode:
        sys.stderr.write(p.stdout + p.stderr)
    return p.returncode


#: The PyTorch the ``rl`` extra is installed on where none is yet: on the machines this project
#: is tested on, pip takes this release as a CPU build from the local disk (36 s, ~1 GB in the
#: venv); a plain ``torch`` (which Stable-Baselines3 asks for) resolves the CUDA build, ~3 GB.
TORCH = "torch==2.13.0"


def ensure_env(extras: str = "test,dev", quiet: bool = False) -> Path:
    """Create .venv if needed and install the project with ``extras``; return its python.

    With the ``rl`` extra, :data:`TORCH` is installed first unless the venv has a torch."""
    if sys.version_info < (3, 11):  # noqa: UP036 - this file may run under any python
        sys.exit(f"origami_sim needs Python >= 3.11; this is {sys.version.split()[0]}")
    py = venv_python()
    if not py.exists():
        try:
            venv.EnvBuilder(with_pip=True).create(VENV)
        except (subprocess.CalledProcessError, OSError) as e:
            sys.exit(
                f"cannot create {VENV} ({e}); on Debian/Ubuntu install the python3-venv "
                "package (apt-get install python3-venv)"
            )
    stamp = VENV / f".installed-{extras.replace(',', '-') or 'base'}"
    pyproject = ROOT / "pyproject.toml"
    if not stamp.exists() or stamp.stat().st_mtime < pyproject.stat().st_mtime:
        what = (
            f"origami_sim{f'[{extras}]' if extras else ''} with numpy, scipy, mujoco, trimesh, "
            "gymnasium, imageio and matplotlib"
        )
        print(
            f"origami_sim: first run: installing {what} into {VENV} "
            "(about 30 s on a fast network; later runs start at once) ...",
            file=sys.stderr,
            flush=True,
        )
        if _run(py, "-m", "pip", "install", "-q", "--upgrade", "pip", quiet=quiet) != 0:
            sys.exit("pip upgrade failed")
        if "rl" in extras.split(",") and not _has_torch(py):
            if _run(py, "-m", "pip", "install", "-q", TORCH, quiet=quiet) != 0:
                sys.exit(f"installing {TORCH} (for the rl extra) failed")
        target = f".[{extras}]" if extras else "."
        if _run(py, "-m", "pip", "install", "-q", "-e", target, quiet=quiet) != 0:
            sys.exit("installing the project failed")
        stamp.touch()
    return py


def _has_torch(py: Path) -> bool:
    """Whether the venv's python finds torch (asked without importing it, so without a
    traceback on a first run, when it is not there yet)."""
    probe = "import importlib.util, sys; sys.exit(importlib.util.find_spec('torch') is None)"
    return subprocess.call([str(py), "-c", probe], cwd=ROOT) == 0


def has_modules(*modules: str) -> bool:
    """Whether this python can import ``modules`` (found without importing them: mujoco must
    not be imported before the CLI picks its headless GL backend)."""
    import importlib.util

    return all(importlib.util.find_spec(m) is not None for m in modules)


def use_project_env(script: str, *modules: str, extras: str = "") -> None:
    """Re-run ``script`` in the project's environment unless this python has ``modules``.

    Every script the docs name starts with this, so plain ``python3 scripts/X.py`` works from
    a fresh clone.
    """
    if not has_modules("origami_sim", *modules):
        reexec_in_env(script, sys.argv[1:], extras)


def reexec_in_env(script: str, argv: list[str], extras: str = "") -> None:
    """Re-run ``script`` with the project environment's python (installing it first)."""
    if os.environ.get(MARK):
        sys.exit("origami_sim: the project environment still lacks its dependencies")
    py = ensure_env(extras, quiet=True)
    os.environ[MARK] = "1"
    os.execv(str(py), [str(py), script, *argv])
