"""The MuJoCo model: what the builder needs to know of a mechanism (:mod:`.description`), the
MJCF builder through MjSpec with its :class:`~origami_sim.model.mjcf.Physical` settings
(:mod:`.mjcf`), and MuJoCo's health (warnings to logging, divergence; :mod:`.health`).

Imports: crease patterns and kinematics below it.
"""
