"""Constraint equations of a generic triangulated mechanism, their Jacobian and its mobility.

Following the paper (eq. 2-7, after Cai et al.), the unknowns are the 3V vertex coordinates
x = (x_0, y_0, z_0, x_1, ...) and the equations are

* rigidity: every plate edge keeps its length, f = |p_i - p_j|² - L_ij² (eq. 2-3); the joint
  constraints (spherical joints at the crease ends) hold automatically once these do;
* boundary conditions: linear equations in the coordinates (eq. 4);
* drive couplings (symmetric drive): every driving angle equals the first one;
* optionally the driving angles themselves prescribed (used by the path follower).

The DOF is the dimension of the Jacobian's null space (eq. 6-7), read from its singular values
with the rank tolerance ``RANK_RTOL``: σ_i counts towards the rank if σ_i > RANK_RTOL·σ_max.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_sim.kinematics.geometry import drive_angles
from origami_sim.patterns.triangulated import Mechanism

Array = NDArray[np.float64]

#: Relative rank tolerance on singular values (the folded-state null directions sit at ~1e-15
#: of σ_max; the smallest non-null singular values of the lattices here are above ~1e-4).
RANK_RTOL = 1e-9


@dataclass(frozen=True, eq=False)
class ConstraintSystem:
    """The constraint equations of a mechanism, f(x) = 0.

    Attributes:
        mechanism: the mechanism.
        couple: include the drive-coupling rows (all driving angles equal).
        labels: one label per equation.
    """

    mechanism: Mechanism
    couple: bool
    labels: tuple[str, ...]

    @property
    def n_vars(self) -> int:
        return 3 * self.mechanism.pattern.n_vertices

    @property
    def n_equations(self) -> int:
        return len(self.labels)

    # Rows: bars, then linear conditions, then couplings.
    def _cond_matrix(self) -> tuple[Array, Array]:
        conds = self.mechanism.conditions
        A = np.zeros((len(conds), self.n_vars))
        for r, c in enumerate(conds):
            for v, axis, coef in c.terms:
                A[r, 3 * v + axis] += coef
        return A, np.array([c.value for c in conds], dtype=float)

    def residual(self, x: Array) -> Array:
        """(n_equations,) f(x) for flattened coordinates x of shape (3V,)."""
        cp = self.mechanism.pattern
        X = x.reshape(-1, 3)
        e = cp.edges
        L0 = np.linalg.norm(cp.vertices[e[:, 1]] - cp.vertices[e[:, 0]], axis=1)
        d = X[e[:, 1]] - X[e[:, 0]]
        bars = np.einsum("ij,ij->i", d, d) - L0**2
        A, b = self._cond_matrix()
        parts = [bars, A @ x - b]
        if self.couple and len(self.mechanism.drives) > 1:
            g = drive_angles(self.mechanism.drives, X)
            parts.append(g[1:] - g[0])
        return np.concatenate(parts)

    def jacobian(self, x: Array) -> Array:
        """(n_equations, 3V) analytic Jacobian ∂f/∂x."""
        cp = self.mechanism.pattern
        X = x.reshape(-1, 3)
        e = cp.edges
        d = X[e[:, 1]] - X[e[:, 0]]
        Jb = np.zeros((e.shape[0], self.n_vars))
        rows = np.arange(e.shape[0])
        for axis in range(3):
            Jb[rows, 3 * e[:, 1] + axis] = 2 * d[:, axis]
            Jb[rows, 3 * e[:, 0] + axis] = -2 * d[:, axis]
        A, _ = self._cond_matrix()
        parts = [Jb, A]
        if self.couple and len(self.mechanism.drives) > 1:
            G = drive_gradients(self.mechanism, x)
            parts.append(G[1:] - G[0])
        return np.concatenate(parts)


def drive_gradient_blocks(mech: Mechanism, x: Array) -> tuple[Array, Array]:
    """(D, 3) gradients ∂γ/∂a and ∂γ/∂b of every driving angle γ = ∠(a, apex, b); the apex's
    is -(∂γ/∂a + ∂γ/∂b).

    With u = a - apex, v = b - apex: ∂γ/∂u = -(v̂ - cos γ·û)/(|u| sin γ), the same with u and
    v swapped for ∂γ/∂v. Raises LinAlgError where a driving angle is at 0 or π (no gradient).
    """
    X = x.reshape(-1, 3)
    apex = np.array([d.apex for d in mech.drives], dtype=np.intp)
    u = X[[d.a for d in mech.drives]] - X[apex]
    v = X[[d.b for d in mech.drives]] - X[apex]
    nu = np.linalg.norm(u, axis=1, keepdims=True)
    nv = np.linalg.norm(v, axis=1, keepdims=True)
    uh, vh = u / nu, v / nv
    c = np.sum(uh * vh, axis=1, keepdims=True)
    sn = np.linalg.norm(np.cross(uh, vh), axis=1, keepdims=True)
    if not (sn > 0).all():
        raise np.linalg.LinAlgError("a driving angle is at 0 or π: it has no gradient")
    return -(vh - c * uh) / (nu * sn), -(uh - c * vh) / (nv * sn)


def drive_gradients(mech: Mechanism, x: Array) -> Array:
    """(D, 3V) gradient of every driving angle ∠(a, apex, b) with respect to x
    (:func:`drive_gradient_blocks`, placed)."""
    gu, gv = drive_gradient_blocks(mech, x)
    G = np.zeros((len(mech.drives), x.size))
    for r, dr in enumerate(mech.drives):
        G[r, 3 * dr.a : 3 * dr.a + 3] += gu[r]
        G[r, 3 * dr.b : 3 * dr.b + 3] += gv[r]
        G[r, 3 * dr.apex : 3 * dr.apex + 3] -= gu[r] + gv[r]
    return G


def constraint_system(mech: Mechanism, *, couple: bool | None = None) -> ConstraintSystem:
    """The constraint system of ``mech``; couplings follow ``mech.coupled`` unless overridden."""
    couple = mech.coupled if couple is None else couple
    cp = mech.pattern
    vn = cp.vertex_names
    labels = [f"l_{vn[i]}{vn[j]}" for i, j in cp.edges.tolist()]
    labels += [c.label for c in mech.conditions]
    if couple:
        labels += [f"{d.name} = {mech.drives[0].name}" for d in mech.drives[1:]]
    return ConstraintSystem(mechanism=mech, couple=couple, labels=tuple(labels))


@dataclass(frozen=True)
class Mobility:
    """The Jacobian's null space at one configuration.

    Attributes:
        shape: (equations, unknowns) of the Jacobian.
        null_dim: dimension of its null space = the DOF at this configuration.
        rank: its numerical rank.
        singular_values: all singular values, descending.
        rtol: the relative rank tolerance used.
    """

    shape: tuple[int, int]
    null_dim: int
    rank: int
    singular_values: Array
    rtol: float

    @property
    def gap(self) -> float:
        """Smallest singular value counted in the rank over σ_max (how clear the rank is)."""
        s = self.singular_values
        return float(s[self.rank - 1] / s[0]) if self.rank else 0.0


def mobility(J: Array, rtol: float = RANK_RTOL) -> Mobility:
    """Null-space dimension of a Jacobian J (m, N), with N - rank(J)."""
    s = np.linalg.svd(J, compute_uv=False)
    rank = int(np.sum(s > rtol * s[0])) if s.size else 0
    return Mobility(
        shape=(int(J.shape[0]), int(J.shape[1])),
        null_dim=int(J.shape[1] - rank),
        rank=rank,
        singular_values=np.asarray(s, dtype=np.float64),
        rtol=rtol,
    )


def numerical_jacobian(system: ConstraintSystem, x: Array, h: float = 1e-6) -> Array:
    """Central finite differences of :meth:`ConstraintSystem.residual` (for checking)."""
    J = np.zeros((system.n_equations, x.size))
    for k in range(x.size):
        dx = np.zeros_like(x)
        dx[k] = h
        J[:, k] = (system.residual(x + dx) - system.residual(x - dx)) / (2 * h)
    return J
