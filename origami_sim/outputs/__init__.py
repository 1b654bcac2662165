"""Outputs: run folders that are complete or absent (:mod:`.outdir`), the summary schema
(:mod:`.summary`), exports other tools read (CSV, FOLD, meshes; :mod:`.export`), plots
(:mod:`.plot`) and offscreen rendering (:mod:`.render`).

Imports: model, kinematics and crease patterns below it (never the simulation).
"""
