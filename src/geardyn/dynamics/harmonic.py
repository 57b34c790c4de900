"""Steady-state harmonic response to mesh transmission errors and unit loads.

Two solvers of (K - w^2 M + i w C) X = F:
- modal summation (thesis eq 3.7.19): X = sum_s phi_s phi_s^T F / (w_s^2 - w^2 + i c_s w),
  c_s = 2 zeta_s w_s (modal damping) or a + b w_s^2 (Rayleigh, C = a M + b K), vectorised
  over speeds and excitations with one modal basis, projected straight onto the requested
  outputs (never forming X at every speed);
- direct solve at each frequency, with the damping matrix the modal damping implies,
  C = M Phi diag(c_s) Phi^T M, used to verify the first.

Outputs are linear functionals y = L X (rows named in ``OutputSet``): DTE of each mesh
r_bi theta_zi + r_bj theta_zj (thesis sec. 4.2 definition), relative displacement along
the line of action h^T X, the dynamic mesh force k (h^T X - e), each bearing's force in
x, y, z, and any named DOF.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..conventions import NDOF_NODE
from ..fe.elements import Output, OutputKey
from ..fe.system import System
from .excitation import MeshExcitation
from .modal import Modes


@dataclass
class OutputSet:
    """Rows of L: a key per row, the (n_out, n_dof) real matrix of the spring parts and,
    for outputs with a damper part (bearing and mesh damping), the rows of that part,
    which the response multiplies by i w."""

    keys: list[OutputKey] = field(default_factory=list)
    rows: list[np.ndarray] = field(default_factory=list)
    units: list[str] = field(default_factory=list)
    damper_rows: dict[int, np.ndarray] = field(default_factory=dict)

    def add(self, key: OutputKey, row: np.ndarray, unit: str = "",
            damper: np.ndarray | None = None) -> None:
        if damper is not None:
            self.damper_rows[len(self.rows)] = damper
        self.keys.append(key)
        self.rows.append(row)
        self.units.append(unit)

    def add_outputs(self, outs: list[Output], n_dof: int) -> None:
        """Add the outputs ``outs`` (their spring rows scattered into one block, their
        damper rows, where they have them, on their own)."""
        block = np.zeros((len(outs), n_dof))
        if outs:  # one scatter for every row: row i's DOFs and coefficients in turn
            at = np.concatenate([o.dofs for o in outs])
            row = np.repeat(np.arange(len(outs)), [len(o.dofs) for o in outs])
            block[row, at] = np.concatenate([o.row_k for o in outs])
        start = len(self.rows)
        for i, o in enumerate(outs):
            if o.row_c is not None:
                damper = self.damper_rows[start + i] = np.zeros(n_dof)
                damper[o.dofs] = o.row_c
        self.keys.extend([o.key for o in outs])
        self.rows.extend(block)
        self.units.extend([o.unit for o in outs])

    @property
    def names(self) -> list[str]:
        return [str(k) for k in self.keys]

    @property
    def L(self) -> np.ndarray:  # noqa: N802
        return np.array(self.rows)

    def index(self, name: str) -> int:
        return self.names.index(name)


STANDARD_KINDS = ("dte", "loa", "bearing", "mesh_force", "coupling")
FORCE_COMPONENTS = ("x", "y", "z")
COUPLING_COMPONENTS = ("x", "y", "z", "theta_z")  # forces and the torque it passes on


def standard_outputs(system: System, dofs: tuple[str, ...] = ()) -> OutputSet:
    """Per mesh its DTE and line-of-action displacement, per bearing its force in x, y,
    z, the named DOFs, then per mesh the spring-damper force k h^T X + c h^T X' (the
    dynamic mesh force once k e is subtracted for the mesh's own excitation), then per
    shaft coupling its forces in x, y, z and the torque it carries (last, so a model
    without couplings has the outputs it always had)."""
    out = OutputSet()
    n = system.n_dof
    # one pass, each kind in element order: DTE and line of action, bearing forces,
    # mesh forces, coupling loads
    groups: tuple[list, list, list, list] = ([], [], [], [])
    for o in system.outputs():
        kind = o.key.kind
        if kind == "dte" or kind == "loa":
            groups[0].append(o)
        elif kind == "bearing":
            if o.key.component in FORCE_COMPONENTS:
                groups[1].append(o)
        elif kind == "mesh_force":
            groups[2].append(o)
        elif kind == "coupling" and o.key.component in COUPLING_COMPONENTS:
            groups[3].append(o)
    out.add_outputs(groups[0] + groups[1], n)
    dm = system.dofmap
    for d in dofs:
        row = np.zeros(n)
        i = dm.index(d)
        row[i] = 1.0
        out.add(OutputKey("dof", d), row, "rad" if i % NDOF_NODE >= 3 else "m")
    out.add_outputs(groups[2] + groups[3], n)
    return out


def modal_damping_coefficients(modes: Modes, damping=None, rayleigh=None) -> np.ndarray:
    """c_s per mode (1/s): 2 zeta_s w_s, or a + b w_s^2 for Rayleigh damping."""
    w = np.sqrt(np.clip(modes.omega2, 0.0, None))
    w[modes.rigid] = 0.0
    if rayleigh is not None:
        a, b = rayleigh
        return a + b * w**2
    z = np.asarray(damping if damping is not None else 0.035, dtype=float)
    if z.ndim == 0 or z.size == 1:
        z = np.full(w.size, float(z.ravel()[0]))
    elif z.size < w.size:
        raise ValueError(f"damping: {z.size} ratios for {w.size} modes")
    return 2.0 * z[: w.size] * w


# speeds per block of the modal sum: each block's (s, 64) complex matrix (98 kB for the
# benchmark's 96 modes) stays in the core's cache from its product to its reciprocal to
# the output product (the whole (s, 500) one, 768 kB, does not: 3.35 -> 3.30 ms per study
# variant, paired; the same numbers bit for bit; docs/decisions/0007, fifth round)
SPEED_BLOCK = 64


def modal_response(modes: Modes, c: np.ndarray, L: np.ndarray, F: np.ndarray,
                   omega: np.ndarray) -> np.ndarray:
    """Y[p, e, o]: output o for load vector F[:, e] at circular frequency omega[p, e].

    Modal summation (thesis eq 3.7.19) with all modes of ``modes``; L (n_out, n_dof),
    F (n_dof, n_exc) complex, omega (n_freq, n_exc) rad/s.
    """
    w2 = np.where(modes.rigid, 0.0, modes.omega2)
    # the modal loads Phi^T F (s, e) and the outputs' modal rows L Phi (o, s) in one
    # projection (Modes.project: without forming Phi where the modes are factored)
    n_p, n_e = omega.shape
    P = modes.project(np.hstack([F.real, F.imag, L.T]))
    G = P[:, :n_e] + 1j * P[:, n_e:2 * n_e]
    LP = P[:, 2 * n_e:].T
    n_o = LP.shape[0]
    # Modes a load does not excite at all (|phi_s^T F| below 1e-12 of the largest, e.g.
    # the axial modes of a shaft no mesh touches) add nothing: leave them out of its sum.
    g = np.abs(G)
    keep = g > 1e-12 * g.max(axis=0)
    if n_e > 1 and np.all(omega == omega[:, :1]):
        # every load at the same frequency (an FRF): one batched matrix product per frequency
        any_ = keep.any(axis=1)
        w2, c, G, LP = w2[any_], c[any_], G[any_], LP[:, any_]
        om = omega[:, :1]
        H = 1.0 / (w2[None, :] - om**2 + 1j * c[None, :] * om)  # (p, s)
        return np.swapaxes((LP[None, :, :] * H[:, None, :]) @ G, 1, 2)
    # One load e at a time: Y[p, o] = sum_s LP[o, s] G_s / (w_s^2 - w_p^2 + i c_s w_p).
    # The denominators divided by G_s are a sum of three outer products,
    # (w_s^2 / G_s) 1 + (1 / G_s)(-w_p^2) + (i c_s / G_s) w_p, then their reciprocal (G_s
    # H_sp, at the cost of the reciprocal alone), and the outputs a real (o, s) @ (s, 2p)
    # product with the complex (s, p) matrix seen as real and imaginary columns (half the
    # work of a complex product). The three outer products are one real (s, 6) @ (6, 2p)
    # product that writes the complex (s, p) matrix as interleaved real and imaginary
    # columns: the real and imaginary coefficients against [1, -w_p^2, w_p] in the even
    # and the odd columns (the same sums as the complex (s, 3) @ (3, p) product, whose
    # second factor is real; twice as fast, the complex one not being made for 3 columns).
    # Rounding: the entries carry w^2 |w_s^2 - w_p^2|^-1 eps relative, at most
    # eps / (2 zeta_s) at resonance (docs/decisions/0007, fourth round).
    Y = np.empty((n_e, n_o, n_p), dtype=complex)  # every load's block written below
    X = np.zeros((6, n_p, 2))  # rows 0-2 against the real parts, 3-5 the imaginary
    X[0, :, 0] = X[3, :, 1] = 1.0
    X2 = X.reshape(6, 2 * n_p)
    counts = keep.sum(axis=0)
    block = max(1, min(SPEED_BLOCK, n_p))  # (no speeds: no block is run)
    # one (s, block) buffer for every load and block of speeds (a fresh one per load paid
    # a page fault per 4 kB)
    Zb = np.empty((int(counts.max()) if n_e else 0) * block, dtype=complex)
    for e in range(n_e):
        k = keep[:, e]
        if not counts[e]:
            Y[e] = 0.0
            continue
        om = omega[:, e]
        X[1, :, 0] = X[4, :, 1] = -(om * om)
        X[2, :, 0] = X[5, :, 1] = om
        inv = 1.0 / G[k, e]
        coef = np.empty((inv.size, 3), dtype=complex)
        coef[:, 0] = w2[k] * inv
        coef[:, 1] = inv
        coef[:, 2] = 1j * c[k] * inv
        C6 = np.hstack([coef.real, coef.imag])
        LPk = LP[:, k]
        Ye = Y[e].view(float)
        for a in range(0, n_p, block):
            b = min(a + block, n_p)
            Z = Zb[: counts[e] * (b - a)].reshape(counts[e], b - a)  # contiguous
            np.matmul(C6, X2[:, 2 * a:2 * b], out=Z.view(float))  # (s, b - a)
            np.reciprocal(Z, out=Z)
            np.matmul(LPk, Z.view(float), out=Ye[:, 2 * a:2 * b])
    return Y.transpose(2, 0, 1)


def element_modal_damping(system: System, modes: Modes) -> np.ndarray:
    """diag(Phi^T C Phi) (1/s) of the elements' damping matrix C (bearing and mesh
    dampers) in the mass-normalised modes.

    The modal summation keeps these diagonal terms and neglects the off-diagonal ones
    (the classical-damping approximation, exact when Phi^T C Phi is diagonal, e.g. C
    proportional to M or K; Hasselman 1976 bounds the error by the coupling ratio
    |c_rs| / |w_r - w_s|): ``solver = "direct"`` solves with the full C and is the
    reference. See docs/decisions/0004-damping.md.
    """
    if system.C is None:
        return np.zeros(modes.shapes.shape[1])
    phi = modes.shapes
    return np.einsum("ij,ij->j", phi, system.C @ phi)


def damping_matrix(system: System, modes: Modes, c: np.ndarray) -> np.ndarray:
    """The damping matrix that modal damping implies: C = M Phi diag(c) Phi^T M (dense)."""
    MP = system.M @ modes.shapes
    return (MP * c[None, :]) @ MP.T


def direct_response(system: System, C, L: np.ndarray, F: np.ndarray,
                    omega: np.ndarray, progress=None) -> np.ndarray:
    """Y[p, e, o] by solving (K - w^2 M + i w C) X = F at every frequency (dense LU for a
    dense C, sparse LU otherwise); the reference the modal summation is checked against."""
    import scipy.sparse as sp

    n_p, n_e = omega.shape
    Y = np.zeros((n_p, n_e, L.shape[0]), dtype=complex)
    dense = not sp.issparse(C)
    if dense:
        import scipy.linalg as la

        K, M = system.K.toarray(), system.M.toarray()
    else:
        import scipy.sparse.linalg as sla

        K, M = system.K.tocsc(), system.M.tocsc()
        C = C.tocsc()
    for p in range(n_p):
        if progress is not None and p % 50 == 0:
            progress("forced response (direct)", p, n_p)
        for e in range(n_e):
            w = omega[p, e]
            A = K - w * w * M + 1j * w * C
            x = la.solve(A, F[:, e]) if dense else sla.spsolve(A, F[:, e])
            Y[p, e] = L @ x
    return Y


def excitation_matrix(exc: list[MeshExcitation]) -> np.ndarray:
    return np.stack([e.force for e in exc], axis=1)
