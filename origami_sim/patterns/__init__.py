"""Crease patterns: the one type every later stage folds, and its producers.

:class:`~origami_sim.patterns.sheet.Sheet` (vertices, polygonal faces, creases with M/V
assignments and target angles) is read from FOLD (:mod:`.sheet`) or SVG (:mod:`.svg`), told by
content (:mod:`.read`), or made by a generator (:mod:`.generators`: Miura-ori, waterbomb,
single vertex). The n² lattice of the paper (:mod:`.trilattice`) is one more producer; its
triangulated form (:mod:`.triangulated`) is what the paper's vertex-coordinate model works on.
Names of vertices, plates and creases come from :mod:`.names`.

Imports: only :mod:`origami_sim.errors` and :mod:`origami_sim.angles` below it (no kinematics,
no mujoco, no gymnasium).
"""
