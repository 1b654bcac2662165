"""Shared test settings: headless rendering and hypothesis's profile."""

import os

# Before anything imports mujoco: render offscreen through EGL (Mesa) as the CLI does.
os.environ.setdefault("MUJOCO_GL", "egl")

from hypothesis import settings

settings.register_profile("ci", max_examples=60, deadline=None)
settings.load_profile("ci")
