"""Natural frequencies and mode shapes: K phi = w^2 M phi, mass-normalised.

Dense ``scipy.linalg.eigh`` for small models, sparse shift-invert Lanczos (ARPACK
``eigsh`` with sigma < 0, so that rigid-body modes are found too) above
``DENSE_LIMIT`` DOFs. Modes are described by kinetic-energy shares per shaft and
component (the style of thesis Table 4.3) and by strain-energy shares per element owner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..conventions import COMPONENT_LABELS, NDOF_NODE
from ..fe.system import System

DENSE_LIMIT = 2000
RIGID_TOL = 1e-8  # |w^2| below RIGID_TOL * (K/M scale) counts as a rigid-body mode
# Stiffness/mass ratios of the DOFs spanning more than this: modes found below the rigid
# tolerance may be elastic modes that double precision cannot tell from rigid-body ones.
SPREAD_LIMIT = 1e-2 / RIGID_TOL
SHAFT_SHARE = 0.10  # a shaft "moves" in a mode when it holds this share of the kinetic energy
COMPONENT_SHARE = 0.10  # a component is named when it holds this share of its shaft's energy


class ModalError(ValueError):
    """The eigenproblem cannot be solved as posed (e.g. an under-constrained model)."""


@dataclass(frozen=True)
class Tridiagonal:
    """The dense eigensolution of S K S (S = M^-1/2, a lumped mass) in factored form:
    S K S = Q Z diag(w^2) Z^T Q^T, with Q the Householder reflectors of LAPACK's dsytrd
    (``reflectors``, ``tau``: below the subdiagonal, lower storage) and Z the eigenvectors
    of the tridiagonal matrix (dstevd): the mass-normalised mode shapes are S Q Z.

    ``project(R)`` gives Phi^T R without forming Phi (Z^T Q^T S R: the reflectors applied
    to R's few columns instead of Z's n), what a forced response needs (the modal forces
    and the outputs' modal rows); ``shapes()`` forms Phi, bit for bit the shapes of
    dsyevd (the same blocked reduction, divide and conquer, and back-transformation)."""

    reflectors: np.ndarray  # (n, n): dsytrd's output, the reflectors below the subdiagonal
    tau: np.ndarray
    z: np.ndarray  # (n, n_modes) eigenvectors of the tridiagonal matrix
    scale: np.ndarray  # S: 1 / sqrt(m) per DOF

    def _apply(self, trans: str, X: np.ndarray) -> np.ndarray:
        """Q X (trans "N") or Q^T X ("T"): LAPACK dormqr on rows 2..n (Q = H(1)...H(n-1),
        each H(i) acting on rows i+1..n, as dormtr applies it for lower storage)."""
        from scipy.linalg.lapack import dormqr

        out = np.array(X, dtype=float, order="F")
        if out.shape[0] > 1 and out.shape[1]:
            # workspace for LAPACK's largest block (64 columns and its 65 x 64 triangular
            # factor), so that the block size is the one dsyevd's back-transformation uses
            part, _, info = dormqr("L", trans, self.reflectors[1:, :-1], self.tau, out[1:],
                                   lwork=64 * out.shape[1] + 65 * 64)
            if info != 0:
                raise ModalError(f"model: LAPACK dormqr failed (info {info})")
            out[1:] = part
        return out

    def shapes(self) -> np.ndarray:
        return self._apply("N", self.z) * self.scale[:, None]

    def project(self, R: np.ndarray) -> np.ndarray:
        return self.z.T @ self._apply("T", R * self.scale[:, None])

    def first(self, count: int) -> Tridiagonal:
        return Tridiagonal(self.reflectors, self.tau, self.z[:, :count], self.scale)


class Modes:
    """Modes of a System: ``omega2`` (rad^2/s^2), mass-normalised ``shapes`` (n_dof x n),
    ``rigid`` (bool per mode).

    Made with the shapes, or with their ``Tridiagonal`` factors (the dense lumped-mass
    solution), from which ``shapes`` is formed on first use and kept; ``project(R)`` =
    Phi^T R either way, without forming Phi from factors."""

    def __init__(self, system: System, omega2: np.ndarray, shapes: np.ndarray | None,
                 rigid: np.ndarray, factors: Tridiagonal | None = None):
        if shapes is None and factors is None:
            raise ValueError("Modes: expected the shapes or their factors")
        self.system, self.omega2, self.rigid = system, omega2, rigid
        self._shapes, self._factors = shapes, factors

    @property
    def shapes(self) -> np.ndarray:
        if self._shapes is None:
            assert self._factors is not None
            self._shapes = self._factors.shapes()
        return self._shapes

    @property
    def count(self) -> int:
        """The number of modes."""
        return int(np.size(self.omega2))

    def project(self, R: np.ndarray) -> np.ndarray:
        """Phi^T R (n_modes x k) for an (n_dof x k) real R."""
        if self._shapes is None and self._factors is not None:
            return self._factors.project(R)
        return self.shapes.T @ R

    def first(self, count: int) -> Modes:
        """The first ``count`` modes."""
        factors = self._factors.first(count) if self._shapes is None and self._factors else None
        return Modes(self.system, self.omega2[:count],
                     None if factors is not None else self.shapes[:, :count],
                     self.rigid[:count], factors)

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies in Hz; rigid-body modes exactly 0."""
        f = np.sqrt(np.clip(self.omega2, 0.0, None)) / (2.0 * np.pi)
        f[self.rigid] = 0.0
        return f

    def kinetic_shares(self) -> np.ndarray:
        """(n_dof, n_modes) share of each mode's kinetic energy in each DOF:
        Re(conj(phi) * (M phi)) (phi * (M phi) for real shapes)."""
        if np.iscomplexobj(self.shapes):
            return np.real(np.conj(self.shapes) * (self.system.M @ self.shapes))
        return self.shapes * (self.system.M @ self.shapes)

    def strain_energy(self) -> list[dict[str, float]]:
        """Per mode, the share of strain energy in each element owner ('mesh:m12', ...)."""
        energies = self.system.strain_energies(self.shapes)
        owners = sorted(energies)
        E = np.array([energies[o] for o in owners])  # (owner, mode)
        out = []
        for k in range(self.shapes.shape[1]):
            if self.rigid[k]:
                out.append({o: 0.0 for o in owners})
                continue
            total = E[:, k].sum()
            out.append({o: float(e / total) for o, e in zip(owners, E[:, k], strict=True)})
        return out

    def describe(self) -> list[str]:
        """Per mode, which shafts move and in which components, e.g. 'θz(1), x-θz(2)'.

        Shafts are numbered in deck order. A shaft is named when it holds at least
        SHAFT_SHARE of the mode's kinetic energy; within it, components holding at least
        COMPONENT_SHARE of that shaft's energy, in DOF order. Shafts that move the same
        way are grouped, as Table 4.3 writes 'θz(1,2,3)'. Disks (``[disks.NAME]``, on their
        shafts' nodes) that hold at least SHAFT_SHARE of the kinetic energy are named
        after the shafts, largest first: 'θz(1,2) [disk motor, load]'.
        """
        dm = self.system.dofmap
        shafts = list(dict.fromkeys(n.shaft for n in dm.nodes))
        ke = np.abs(self.kinetic_shares())
        shaft_idx = np.repeat([shafts.index(n.shaft) for n in dm.nodes], NDOF_NODE)
        comp = dm.component_of_dof()
        disk_ke = self.system.kinetic_energies(self.shapes)
        total_ke = 0.5 * ke.sum(axis=0)
        descr = []
        for k in range(ke.shape[1]):
            e = np.zeros((len(shafts), NDOF_NODE))
            np.add.at(e, (shaft_idx, comp), ke[:, k])
            e /= e.sum()
            parts: list[tuple[str, list[int]]] = []
            for s in range(len(shafts)):
                es = e[s].sum()
                if es < SHAFT_SHARE:
                    continue
                label = "-".join(COMPONENT_LABELS[c] for c in range(NDOF_NODE)
                                 if e[s, c] >= COMPONENT_SHARE * es)
                for lab, ss in parts:
                    if lab == label:
                        ss.append(s + 1)
                        break
                else:
                    parts.append((label, [s + 1]))
            text = ", ".join(f"{lab}({','.join(map(str, ss))})" for lab, ss in parts)
            big = sorted(((e[k], n.removeprefix("disk:")) for n, e in disk_ke.items()
                          if abs(e[k]) >= SHAFT_SHARE * total_ke[k]), reverse=True)
            if big:
                text += f" [disk {', '.join(n for _, n in big)}]"
            descr.append(text + (" rigid body" if self.rigid[k] else ""))
        return descr


def _scale(kd: np.ndarray, md: np.ndarray) -> float:
    """The K/M scale of the rigid-mode tolerance, from the diagonals of K and M."""
    return float(np.max(np.abs(kd)) / np.max(md))


def solve_modes(system: System, count: int | None = None, dense: bool | None = None) -> Modes:
    """Lowest ``count`` modes (all if None and dense). Raises ModalError if the model has
    more rigid-body modes than ``system.expected_rigid_modes``."""
    n = system.n_dof
    if dense is None:
        dense = n <= DENSE_LIMIT
    factors = None
    if dense:
        import scipy.linalg as la

        # Measured on the 2-core machine (benchmarks/modal.py): for the 126-DOF benchmark
        # one or two OpenBLAS threads take the same time and a threadpool limit costs
        # 0.5 ms per call, so BLAS threads are left as the caller set them.
        K = system.K.toarray()
        if system.M.nnz == n:  # lumped (diagonal) mass: a standard symmetric problem
            from scipy.linalg.lapack import dstevd, dsytrd

            md = system.M.diagonal()
            scale = _scale(np.diag(K), md)  # K's diagonal before K is scaled in place
            s = 1.0 / np.sqrt(md)
            # dsyevd's steps one by one (blocked reduction to tridiagonal form, divide
            # and conquer on it), the back-transformation left to Tridiagonal: a forced
            # response projects onto a few columns instead (0.85 ms instead of 0.98 for
            # the 126-DOF benchmark; eigenvalues and shapes bit for bit dsyevd's)
            K *= s[:, None]  # S K S in place (the products of K * s * s', in that order)
            K *= s[None, :]
            c, d, e, tau, info = dsytrd(K, lower=1, overwrite_a=1, lwork=max(1, 64 * n))
            if info == 0:
                w2, z, info = dstevd(d, e, compute_v=1)
            if info != 0:  # not converged: refused below with the non-finite results
                w2, z = np.full(n, np.nan), np.full((n, n), np.nan)
            if count is not None:
                w2, z = w2[:count], z[:, :count]
            factors = Tridiagonal(c, tau, z, s)
            # the shapes S Q z are finite exactly when z is (Q is orthogonal), and z's
            # entries (|z| <= 1, orthonormal columns) exactly when their sum is
            finite = bool(np.isfinite(w2).all() and np.isfinite(z.sum()))
        else:
            w2, v = la.eigh(K, system.M.toarray(), driver="gvd")
            if count is not None:
                w2, v = w2[:count], v[:, :count]
    else:
        import scipy.sparse.linalg as sla

        k = min(count or 20, n - 2)
        sigma = -1.0  # below every eigenvalue (K is semi-definite), so rigid modes come too
        w2, v = sla.eigsh(system.K.tocsc(), k=k, M=system.M.tocsc(), sigma=sigma, which="LM")
        order = np.argsort(w2)
        w2, v = w2[order], v[:, order]
        # eigsh returns M-orthonormal vectors already; renormalise against round-off
        v = v / np.sqrt(np.einsum("ij,ij->j", v, system.M @ v))
    if factors is None:
        finite = bool(np.all(np.isfinite(w2)) and np.all(np.isfinite(v)))
        scale = _scale(system.K.diagonal(), system.M.diagonal())
    if not finite:
        raise ModalError("model: the eigenproblem gives non-finite results: expected "
                         "stiffness and "
                         "mass values that double precision can represent together"
                         + _ill_conditioned(system, force=True))
    rigid = np.abs(w2) < RIGID_TOL * scale
    n_rigid = int(rigid.sum())
    modes = Modes(system, w2, None if factors is not None else v, rigid, factors)
    if n_rigid > system.expected_rigid_modes:
        raise ModalError(_ill_conditioned(system, n_rigid)
                         or _underconstrained_message(system, modes.shapes[:, rigid], n_rigid))
    return modes


_TABLES = {"bearing": "bearings", "mesh": "meshes", "shaft": "shafts", "gear": "gears"}


def _ill_conditioned(system: System, n_rigid: int = 0, force: bool = False) -> str:
    """A message naming the stiffest element, if the DOFs' stiffness/mass ratios span more
    than double precision resolves beside rigid-body modes (SPREAD_LIMIT); else ''."""
    kd, md = np.abs(system.K.diagonal()), system.M.diagonal()
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(md > 0, kd / np.where(md > 0, md, 1.0), 0.0)
    pos = ratio[np.isfinite(ratio) & (ratio > 0)]
    if pos.size == 0:
        return ""
    spread = float(pos.max() / pos.min())
    if not (force or spread > SPREAD_LIMIT):
        return ""
    i = int(np.nanargmax(np.where(np.isfinite(ratio), ratio, -1.0)))
    names = system.dofmap.names()
    owner, k_max = "", 0.0
    for el in system.elements:
        blocks = el.K()
        if blocks is None:
            continue
        for dofs, k in zip(el.dofs(), blocks, strict=True):
            hit = np.flatnonzero(dofs == i)
            if hit.size:
                kii = abs(float(k[hit[0], hit[0]]))
                if kii > k_max:
                    owner, k_max = el.name, kii
    kind, _, name = owner.partition(":")
    where = (f"{_TABLES.get(kind, kind)}.{name}" if name else "model")
    if force:
        return f" (the stiffest element is {where} at DOF {names[i]})" if owner else ""
    return (
        f"{where}: the model is ill-conditioned, not under-constrained: {n_rigid} modes fall "
        "below the "
        f"rigid-body tolerance where its physics allows {system.expected_rigid_modes}, because "
        f"the stiffness/mass ratios of its DOFs span {spread:.3g} (more than {SPREAD_LIMIT:.0e}"
        f", beyond what double precision resolves beside the rigid-body modes); the stiffest "
        f"element is {where} (diagonal stiffness {k_max:.3g} at DOF {names[i]}): "
        "expected stiffnesses, moduli and element lengths within a few decades of the rest "
        "of the model"
    )


def _underconstrained_message(system: System, shapes: np.ndarray, n_rigid: int) -> str:
    dm = system.dofmap
    ke = np.abs(shapes * (system.M @ shapes)).sum(axis=1)
    shafts = dm.shaft_of_dof()
    comp = dm.component_of_dof()
    worst: dict[str, set[str]] = {}
    for i in np.argsort(ke)[::-1][: 6 * 4]:
        if ke[i] > 0.05 * ke.max():
            worst.setdefault(shafts[i], set()).add(COMPONENT_LABELS[comp[i]])
    where = "; ".join(f"shaft '{s}' free in {', '.join(sorted(c))}" for s, c in worst.items())
    return (
        f"bearings: the model has {n_rigid} rigid-body modes where its physics allows "
        f"{system.expected_rigid_modes} (one rotation per gear train without torsional "
        f"restraint); expected bearings that hold every shaft ({where})"
    )


def whirl_modes(system: System, speed: float, count: int | None = None):
    """Modes at input-shaft speed ``speed`` (rad/s) with the gyroscopic terms of every
    shaft and gear at its own speed (``System.G``) and the elements' damping: a
    ``Modes`` (complex shapes; omega2 from the damped frequencies) for the descriptions
    and strain energy, and the ``geardyn.dynamics.whirl.Whirl`` with forward/backward
    labels and damping ratios."""
    from .whirl import solve_whirl

    w = solve_whirl(system.K, system.M, system.G, system.C, speed=speed, count=count,
                    component_of_dof=system.dofmap.component_of_dof(),
                    expected_rigid_modes=system.expected_rigid_modes,
                    spin_direction=np.sign(system.spin_of_dof()))
    omega = 2.0 * np.pi * w.frequencies_hz
    return Modes(system, omega**2, w.shapes, w.rigid), w
