"""What every model shows besides its plates: the floor, the light, the cameras fitted to what
the mechanism can reach, the colours of the sheet's sides and its creases, the sensors."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from origami_sim.model.mjcf.physical import Array, Physical
from origami_sim.patterns import names


def _look_at(eye: Array, target: Array) -> Array:
    """Quaternion of a camera at ``eye`` looking at ``target`` with world +z up-ish."""
    back = eye - target
    back = back / np.linalg.norm(back)
    up = np.array([0.0, 0.0, 1.0]) if abs(back[2]) < 0.99 else np.array([0.0, 1.0, 0.0])
    x = np.cross(up, back)
    x /= np.linalg.norm(x)
    y = np.cross(back, x)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([x, y, back]).ravel())
    return quat


#: Camera field of view [deg] and the frame aspect the cameras are fitted for (640x480).
FOVY = 40.0

ASPECT = 4.0 / 3.0

#: Colours: the sheet's front (+z side in the flat sheet) and back, and the held plate.
FRONT_RGBA = (0.80, 0.55, 0.30, 1.0)

BACK_RGBA = (0.32, 0.50, 0.68, 1.0)

HELD_RGBA = (0.55, 0.55, 0.55, 1.0)

#: Mountain and valley crease lines in renders (the usual red and blue).
MOUNTAIN_RGBA = (0.85, 0.10, 0.10, 1.0)

VALLEY_RGBA = (0.10, 0.25, 0.90, 1.0)


def fit_camera(
    points: Array, direction: Array, fovy: float = FOVY, aspect: float = ASPECT
) -> Array:
    """Eye position of a camera looking along ``direction`` that frames every point.

    Iterates on the aim point and the distance until the points' projection is centred in
    the frame and spans 1/1.08 of its width or height (whichever binds), so the sheet fills
    most of the frame without leaving it.
    """
    fwd = direction / np.linalg.norm(direction)
    up0 = np.array([0.0, 0.0, 1.0]) if abs(fwd[2]) < 0.99 else np.array([0.0, 1.0, 0.0])
    right = np.cross(fwd, up0)
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    ty = math.tan(math.radians(fovy) / 2)
    tx = ty * aspect
    aim = 0.5 * (points.min(axis=0) + points.max(axis=0))
    dist = 3.0 * float(np.ptp(points, axis=0).max()) + 1e-9
    for _ in range(60):
        eye = aim - fwd * dist
        rel = points - eye
        depth = np.maximum(rel @ fwd, 1e-9)
        u = (rel @ right) / (depth * tx)  # -1..1 across the frame
        v = (rel @ up) / (depth * ty)
        umid, vmid = 0.5 * (u.max() + u.min()), 0.5 * (v.max() + v.min())
        span = max(0.5 * float(np.ptp(u)), 0.5 * float(np.ptp(v)))
        d = float(np.median(depth))
        aim = aim + right * (umid * d * tx) + up * (vmid * d * ty)
        dist *= 0.3 + 0.7 * span * 1.08
    return np.asarray(aim - fwd * dist, dtype=float)


def add_assets(spec: mujoco.MjSpec) -> None:
    """Sky, floor texture and the materials of the sheet's two sides."""
    for name, kind, builtin, rgb1, rgb2 in (
        ("sky", "SKYBOX", "GRADIENT", [0.80, 0.84, 0.90], [0.35, 0.40, 0.48]),
        ("floor", "2D", "CHECKER", [0.62, 0.64, 0.66], [0.54, 0.56, 0.58]),
    ):
        spec.add_texture(
            name=name,
            type=getattr(mujoco.mjtTexture, f"mjTEXTURE_{kind}"),
            builtin=getattr(mujoco.mjtBuiltin, f"mjBUILTIN_{builtin}"),
            rgb1=rgb1,
            rgb2=rgb2,
            width=256,
            height=256,
        )
    floor = spec.add_material(name="floor", texrepeat=[8, 8], reflectance=0.0)
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    # Moderate specular and no emission: the shading stays visible on every face.
    for name, rgba in (("front", FRONT_RGBA), ("back", BACK_RGBA), ("held", HELD_RGBA)):
        spec.add_material(name=name, rgba=list(rgba), specular=0.1, shininess=0.3)


def _add_sensors(spec: mujoco.MjSpec, joints: list[str]) -> None:
    """A jointpos sensor on every hinge."""
    for j in joints:
        spec.add_sensor(
            name=names.sensor(j),
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=j,
        )


def add_scene(spec: mujoco.MjSpec, flat: Array, motion: Array | None, phys: Physical) -> None:
    """Floor (visual only) under the whole motion, a shadow-casting light, fitted cameras.

    ``flat`` (V, 3) and ``motion`` (k, V, 3) are in plate sides."""
    s = phys.side
    motion = motion if motion is not None and motion.size else None
    pts = (flat if motion is None else motion.reshape(-1, 3)) * s
    pts = np.vstack([pts, flat * s])  # the flat sheet too
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    size = float(np.ptp(pts, axis=0).max())
    spec.stat.extent = size
    spec.stat.center = (0.5 * (lo + hi)).tolist()
    vis = spec.visual
    vis.global_.offwidth = 1280
    vis.global_.offheight = 960
    vis.global_.fovy = FOVY
    vis.quality.shadowsize = 2048
    vis.map.shadowclip = 3.0  # the shadow map covers the floor in view: no acne at its edge
    vis.headlight.ambient = [0.22, 0.22, 0.22]
    vis.headlight.diffuse = [0.28, 0.28, 0.28]
    vis.headlight.specular = [0.0, 0.0, 0.0]
    floor_z = float(lo[2]) - phys.thickness - 0.15 * size
    wb = spec.worldbody
    wb.add_geom(
        name=names.FLOOR,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[2 * size, 2 * size, 0.1 * size],
        pos=[float(0.5 * (lo[0] + hi[0])), float(0.5 * (lo[1] + hi[1])), floor_z],
        material="floor",
        contype=0,
        conaffinity=0,
        group=0,
    )
    for cam, direction in (
        ("overview", np.array([-0.45, 1.0, -0.75])),
        ("top", np.array([0.0, 1e-3, -1.0])),
        ("side", np.array([-1.0, 0.0, -0.2])),
    ):
        eye = fit_camera(pts, direction)
        target = eye + direction / np.linalg.norm(direction)
        wb.add_camera(name=cam, pos=eye.tolist(), quat=_look_at(eye, target).tolist(), fovy=FOVY)
    wb.add_light(
        name="sun",
        pos=[float(lo[0]) - 0.5 * size, float(lo[1]) - 0.8 * size, float(hi[2]) + 2.0 * size],
        dir=[0.35, 0.55, -1.0],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        castshadow=True,
        diffuse=[0.5, 0.5, 0.5],
        specular=[0.1, 0.1, 0.1],
        ambient=[0.1, 0.1, 0.1],
    )


def sheet_scene(spec: mujoco.MjSpec, X: Array, thickness: float) -> None:
    """The rigid models' scene (floor, light, the overview / top / side cameras) for a sheet
    of flat node positions X (V, 3) [m], fitted to everything it can reach: the flat sheet
    lifted and lowered by its own size (a folded sheet stands up from its held triangle).
    The compliant models' scene, for video."""
    add_assets(spec)
    # add_scene reads positions in plate sides x side: metres here, side 1.
    size = float(np.ptp(X, axis=0).max())
    lift = np.array([0.0, 0.0, 0.6 * size])
    reach = np.stack([X + lift, X - lift])
    add_scene(spec, X, reach, Physical(side=1.0, thickness=min(max(thickness, 1e-4), 0.2)))


def tree_depth(parent: list[int], f: int) -> int:
    """Depth of node ``f`` in the tree ``parent`` (-1 at the root): 0 for the root."""
    d = 0
    while parent[f] != -1:
        f = parent[f]
        d += 1
    return d


def add_plate_geoms(
    b: mujoco.MjsBody, mesh: str, plate: str, held: bool, density: float, suffix: str = ""
) -> None:
    """A plate's (or plate piece's) geoms: the whole bevelled solid for collision and mass
    (hidden, group 3) and its front and back halves, visual only, in the sides' colours (the
    held plate grey)."""
    b.add_geom(
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=mesh,
        density=density,
        group=3,
        rgba=[0.5, 0.5, 0.5, 0.0],
        name=f"{names.geom(plate)}{suffix}",
    )
    for side_name in ("front", "back"):
        b.add_geom(
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=f"{mesh}_{side_name}",
            material="held" if held else side_name,
            contype=0,
            conaffinity=0,
            density=0.0,
            group=1,
            name=f"{names.visual_geom(plate, side_name)}{suffix}",
        )
