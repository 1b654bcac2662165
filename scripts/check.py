"""Run the whole test suite in the project's own virtual environment, installing it first.

    python3 scripts/check.py            # lint, format check, type check, tests
    python3 scripts/check.py -- -k cli  # extra arguments go to pytest

Creates ``.venv`` beside the project (or reuses it), installs the package with its ``test``
and ``dev`` extras, then runs ``ruff check``, ``ruff format --check``, ``mypy`` and ``pytest``.
Exits non-zero if any of them fails. Needs only Python >= 3.11 with its ``venv`` module (on
Debian and Ubuntu: the ``python3-venv`` package).
"""

from __future__ import annotations

import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / ".venv"


def venv_python() -> Path:
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def run(*cmd: str | os.PathLike[str], env: dict[str, str] | None = None) -> int:
    print("+", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.call([str(c) for c in cmd], cwd=ROOT, env=env)


def ensure_env() -> Path:
    py = venv_python()
    if not py.exists():
        try:
            venv.EnvBuilder(with_pip=True).create(VENV)
        except (subprocess.CalledProcessError, OSError) as e:
            sys.exit(
                f"check.py: cannot create {VENV} ({e}); on Debian/Ubuntu install the "
                "python3-venv package (apt-get install python3-venv)"
            )
    stamp = VENV / ".installed"
    pyproject = ROOT / "pyproject.toml"
    if not stamp.exists() or stamp.stat().st_mtime < pyproject.stat().st_mtime:
        if run(py, "-m", "pip", "install", "-q", "--upgrade", "pip") != 0:
            sys.exit("check.py: pip upgrade failed")
        if run(py, "-m", "pip", "install", "-q", "-e", ".[test,dev]") != 0:
            sys.exit("check.py: installing the project failed")
        stamp.touch()
    return py


def main(argv: list[str]) -> int:
    py = ensure_env()
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")  # headless rendering (Mesa's EGL)
    steps: list[tuple[str | os.PathLike[str], ...]] = [
        (py, "-m", "ruff", "check", "."),
        (py, "-m", "ruff", "format", "--check", "."),
        (py, "-m", "mypy"),
        (py, "-m", "pytest", *argv),
    ]
    failed = [" ".join(str(c) for c in s[1:4]) for s in steps if run(*s, env=env) != 0]
    if failed:
        print(f"check.py: FAILED: {', '.join(failed)}", file=sys.stderr)
        return 1
    print("check.py: all checks passed")
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["--"]:
        args = args[1:]
    sys.exit(main(args))
