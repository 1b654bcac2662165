"""Kinematics: pure NumPy/SciPy, never mujoco or gymnasium.

Generic, for any crease pattern: :mod:`.rigid` (closure of the plates' loops, branch finding
at flat, drives, path following), :mod:`.folding` (a crease pattern as a mechanism: branch,
drive, path and the reference fold angles at measured drives), :mod:`.compliant` (the
bar-and-hinge energy and its quasi-static solver), :mod:`.contact` (fold limits of thick
plates, plate-pair tests), :mod:`.solids` (thick plates as prisms), :mod:`.geometry` and
:mod:`.vectors`.

The n² lattice's closed forms and the paper's analysis: :mod:`.lattice`.
"""
