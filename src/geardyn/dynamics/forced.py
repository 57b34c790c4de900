"""Forced response of a gearbox to its meshes' transmission errors over input speed.

``forced_response`` evaluates every (mesh, harmonic) excitation at every input speed with
one modal basis (or the direct solver), projected onto the standard outputs; the result
keeps per-order complex amplitudes and combines them on request.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from ..fe.elements import OutputKey
from ..fe.system import System
from ..model.gearbox import Gearbox
from . import combine as cmb
from .excitation import MeshExcitation, excitations
from .harmonic import (
    OutputSet,
    damping_matrix,
    direct_response,
    element_modal_damping,
    excitation_matrix,
    modal_damping_coefficients,
    modal_response,
    standard_outputs,
)
from .modal import DENSE_LIMIT, Modes, solve_modes

COMBINES = ("peak", "orders", "draca2006")


class ResponseError(ValueError):
    """Forced-response settings that cannot be used (named field, value, expectation)."""


@dataclass
class ForcedResponse:
    """Per-order complex amplitudes Y[speed, excitation, output] and what they mean.

    speeds: input shaft speeds, rad/s; keys: what each output is (``OutputKey``: kind
    'dte', 'loa', 'mesh_force', 'bearing' or 'dof', the element, the component); outputs:
    their text forms ('dte:m12', 'bearing:b6:x', 'dof:g1:theta_z'); units: m, N, rad.
    """

    speeds: np.ndarray
    excitations: list[MeshExcitation]
    outputs: list[str]
    Y: np.ndarray
    modes: Modes
    n_modes_used: int
    keys: list[OutputKey] = field(default_factory=list)
    units: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.keys:
            self.keys = [OutputKey.parse(o) for o in self.outputs]

    def elements(self, kind: str) -> list[str]:
        """Names of the meshes, bearings or DOFs with outputs of ``kind``, in order."""
        return list(dict.fromkeys(k.element for k in self.keys if k.kind == kind))

    @property
    def rpm(self) -> np.ndarray:
        return self.speeds * 60.0 / (2.0 * np.pi)

    def frequencies_hz(self) -> np.ndarray:
        """(n_speed, n_exc) excitation frequencies."""
        per_rev = np.array([float(e.per_rev) for e in self.excitations])
        return self.speeds[:, None] * per_rev[None, :] / (2.0 * np.pi)

    def _cols(self, names: list[str]) -> np.ndarray:
        idx = [self.outputs.index(n) for n in names]
        return self.Y[:, :, idx]

    def combined(self, names: list[str], how: str = "peak") -> np.ndarray:
        """Combined magnitude over all excitations of the vector of outputs ``names``
        (one name: |y|; ['bearing:b6:x', 'bearing:b6:y']: the radial force)."""
        Y = self._cols(names)
        if how == "peak":
            n = cmb.harmonic_numbers([e.per_rev for e in self.excitations])
            return cmb.time_peak(Y, n)[0]
        if how == "orders":
            return cmb.largest_order(Y)
        if how == "draca2006":
            return cmb.draca2006_sum(Y)
        raise ResponseError(f"response.combine = {how!r}: expected one of {COMBINES}")

    def combined_groups(self, groups: list[list[str]], how: str = "peak") -> np.ndarray:
        """(n_speed, len(groups)): ``combined(g, how)`` of each group g of output names.

        For "draca2006" the terms |sum_e Y_ec|^2 are computed once for every output and
        each group sums its own columns: the same numbers (bit for bit) as one
        ``combined`` call per group, without summing Y over the excitations per group."""
        if how != "draca2006":
            return np.stack([self.combined(g, how) for g in groups], axis=1)
        parts = cmb.draca2006_parts(self.Y)
        width = max(len(g) for g in groups)
        if width > 2:  # the general case, one group at a time
            col = {name: i for i, name in reversed(list(enumerate(self.outputs)))}  # first
            return np.stack([np.sqrt(np.ascontiguousarray(parts[:, [col[n] for n in g]])
                                     .sum(axis=1))
                             for g in groups], axis=1)
        # groups of one or two columns (a scalar, or x and y): every group at once, a
        # single column plus zero (exact) or the sum of the two, as the per-group sum
        idx = _group_columns(tuple(self.outputs), tuple(map(tuple, groups)), width)
        # by rows of the (output, speed) terms (contiguous for modal_response's layout)
        padded = np.concatenate([parts.T, np.zeros((1, parts.shape[0]))], axis=0)
        total = padded[idx[:, 0]]
        if width == 2:
            total += padded[idx[:, 1]]
        return np.sqrt(total, out=total).T


@functools.lru_cache(maxsize=64)
def _group_columns(outputs: tuple[str, ...], groups: tuple[tuple[str, ...], ...],
                   width: int) -> np.ndarray:
    """(group, width) column of each group's outputs (the first output of a name), padded
    with the column after the last: a pure function of the names (read-only)."""
    col = {name: i for i, name in reversed(list(enumerate(outputs)))}
    idx = np.array([[col[n] for n in g] + [len(outputs)] * (width - len(g)) for g in groups])
    idx.flags.writeable = False
    return idx


def _outputs(system: System, dofs) -> OutputSet:
    try:
        return standard_outputs(system, dofs)
    except KeyError as exc:
        bad = next(d for d in dofs if not _has(system, d))
        raise ResponseError(f"response.dofs: {bad!r}: {exc.args[0]}") from None


def _has(system: System, name: str) -> bool:
    try:
        system.dofmap.index(name)
        return True
    except KeyError:
        return False


def forced_response(gb: Gearbox, system: System, modes: Modes | None = None,
                    speeds: np.ndarray | None = None, solver: str | None = None,
                    n_modes: int | None = None, progress=None) -> ForcedResponse:
    """Per-order response of ``gb`` to its STE over ``speeds`` (rad/s; default: the
    deck's response speeds)."""
    r = gb.response
    if speeds is None:
        if r is None:
            raise ResponseError(
                "response: missing table: expected [response] with a speed range")
        speeds = r.speed_array
    speeds = np.asarray(speeds, dtype=float)
    solver = solver or (r.solver if r else "modal")
    n_modes = n_modes if n_modes is not None else (r.modes if r else None)
    dofs = r.dofs if r else ()
    exc = excitations(gb, system)
    if not exc:
        raise ResponseError("meshes: no STE harmonics: expected meshes.NAME.ste entries")
    outs = _outputs(system, dofs)
    if modes is None:
        modes = solve_modes(system, count=None if solver == "direct" else n_modes)
    basis = modes  # the direct solve's damping matrix uses every mode at hand
    if n_modes is not None and n_modes < modes.count:
        modes = modes.first(n_modes)
    try:
        c = modal_damping_coefficients(modes, r.damping if r else None,
                                       r.rayleigh if r else None)
    except ValueError as e:
        raise ResponseError(f"response.damping: {e}") from None
    F = excitation_matrix(exc)
    omega = speeds[:, None] * np.array([float(e.per_rev) for e in exc])[None, :]
    # damper parts of outputs (bearing and mesh damping) ride along as extra rows, then
    # enter as i w (row_c X)
    damped = sorted(outs.damper_rows)
    L = outs.L
    if damped:
        L = np.vstack([L, np.array([outs.damper_rows[i] for i in damped])])
    if solver == "modal":
        if system.C is not None:
            c = c + element_modal_damping(system, modes)
        Y = modal_response(modes, c, L, F, omega)
    else:
        if r is not None and r.rayleigh is not None:
            C = r.rayleigh[0] * system.M + r.rayleigh[1] * system.K
        else:
            # modal damping implies C = M Phi diag(c) Phi^T M over the whole basis: the
            # ``modes`` truncation belongs to the modal sum, not to the physics (large
            # sparse models: the modes computed; use Rayleigh damping for a sparse C)
            if basis.count < system.n_dof <= DENSE_LIMIT:
                basis = solve_modes(system)
            try:
                cb = modal_damping_coefficients(basis, r.damping if r else None)
            except ValueError as e:
                raise ResponseError(f"response.damping: {e}") from None
            C = damping_matrix(system, basis, cb)
        if system.C is not None:
            C = C + (system.C.toarray() if not hasattr(C, "tocsc") else system.C)
        Y = direct_response(system, C, L, F, omega, progress=progress)
    if damped:
        n_out = len(outs.keys)
        Y[:, :, damped] += 1j * omega[:, :, None] * Y[:, :, n_out:]
        Y = Y[:, :, :n_out]
    names = list(outs.names)
    # dynamic mesh force k (h^T X - e) (+ c h^T X'): the spring-damper force of each mesh
    for k, ex in enumerate(exc):
        j = names.index(f"mesh_force:{ex.mesh}")
        Y[:, k, j] -= system.meshes[ex.mesh].stiffness * ex.amplitude
    return ForcedResponse(speeds, exc, names, Y, modes, modes.count, list(outs.keys),
                          list(outs.units))
