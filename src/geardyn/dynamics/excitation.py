"""Transmission-error excitation of the meshes: frequencies, phases, force vectors.

Each mesh's static transmission error is a Fourier series over its mesh cycle,
e(t) = sum_r e_r sin(r w_m t + Gamma_r + r Pi)  (thesis eq 3.4.3). In the equations of
motion M X'' + K X = k e h (the spring force of the mesh is k (h^T X - e)). Complex
amplitudes follow x(t) = Re(X exp(i w t)), so e_r sin(theta) has amplitude -i e_r.

Frequencies are exact multiples of the input shaft speed: mesh order = z_driver times the
driver shaft's speed ratio (from the tooth counts), kept as a Fraction so that the common
period of several meshes is known exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..fe.system import System
from ..model.gearbox import Gearbox, Mesh, ModelError
from ..model.layout import coupled_shafts, train


@dataclass(frozen=True)
class MeshExcitation:
    """One harmonic of one mesh's transmission error.

    per_rev: excitation frequency / input shaft frequency (exact).
    amplitude: complex amplitude of e (m). force: complex force vector k e h (n_dof).
    """

    mesh: str
    order: int
    per_rev: Fraction
    amplitude: complex
    force: np.ndarray


def mesh_orders(gb: Gearbox) -> dict[str, Fraction]:
    """Mesh frequency per input shaft revolution, per mesh: z_driver * n_driver / n_input,
    exact from the tooth counts (thesis: w12 = 30 W1, w34 = 15 W1)."""
    states = train(gb)
    # the first mesh (in deck order) whose driven gear sits on each shaft
    parents: dict[str, Mesh] = {}
    for pm in gb.meshes.values():
        parents.setdefault(gb.gears[pm.gears[1]].shaft, pm)
    out = {}
    for name, m in gb.meshes.items():
        gi = gb.gears[m.gears[0]]
        num = den = 1  # the exact ratio along the train, from the tooth counts
        shaft = gi.shaft
        if shaft not in states:
            raise ModelError(f"meshes.{name}", list(m.gears),
                             "expected a mesh driven from the input "
                             "shaft: its speed, and so its mesh frequency, is unknown")
        while shaft != gb.operation.input_shaft:
            parent = parents.get(shaft)
            if parent is None:  # driven through a coupling (speed ratio 1)
                shaft = next(a if b == shaft else b for _, a, b in coupled_shafts(gb)
                             if shaft in (a, b)
                             and states[a if b == shaft else b].depth < states[shaft].depth)
                continue
            num *= gb.gears[parent.gears[0]].geometry.teeth
            den *= gb.gears[parent.gears[1]].geometry.teeth
            shaft = gb.gears[parent.gears[0]].shaft
        ratio = Fraction(num, den)
        assert math.isclose(float(ratio), states[gi.shaft].speed_ratio, rel_tol=1e-12)
        out[name] = ratio * gi.geometry.teeth
    return out


def mesh_phases(gb: Gearbox) -> dict[str, float]:
    """Phase Pi of each mesh's TE relative to the first mesh (rad of its mesh cycle),
    thesis eqs 3.4.4-3.4.5 generalised: Pi = 0 for a mesh driven from the input shaft; a
    mesh whose driver sits on the shaft of a parent mesh's driven gear has

        Pi = Pi_parent N_driver / N_parent_driven + N_driver theta,

    theta the angle that shaft turns through, in its own sense of rotation, from the
    moment the parent's reference tooth pair is at the parent's pitch point (at
    alpha_parent + pi from its axis) until this mesh's reference tooth, gamma ahead of the
    parent's driven reference tooth, reaches this mesh's pitch point (at alpha): the first
    such moment, so theta = (sense (alpha - alpha_parent - pi) - gamma) mod 2 pi. The
    parent's phase enters unreduced (a time shift of the parent's reference event), scaled
    to this mesh's cycle (N_driver / N_parent_driven times the frequency); only the
    result is reduced to (-pi, pi]. For the benchmark (intermediate shaft clockwise)
    Pi34 = 30 x 174 deg = 180 deg (mod 360), the thesis' value; a mirror image (sense of
    rotation reversed) or a rotated layout gives the same phases. A deck ``phase``
    overrides the formula."""
    states = train(gb)
    unreduced: dict[str, float] = {}

    def phase(name: str) -> float:
        if name in unreduced:
            return unreduced[name]
        m = gb.meshes[name]
        gi = gb.gears[m.gears[0]]
        parent = next((pn for pn, pm in gb.meshes.items()
                       if gb.gears[pm.gears[1]].shaft == gi.shaft), None)
        if m.phase is not None:
            unreduced[name] = m.phase
        elif parent is None or gi.shaft not in states:
            unreduced[name] = 0.0
        else:
            pm = gb.meshes[parent]
            sense = states[gi.shaft].direction  # +1 ccw
            theta = (sense * (m.alpha - pm.alpha - math.pi) - m.gamma) % (2 * math.pi)
            n_drv, n_parent = gi.geometry.teeth, gb.gears[pm.gears[1]].geometry.teeth
            unreduced[name] = phase(parent) * n_drv / n_parent + n_drv * theta
        return unreduced[name]

    return {name: math.remainder(phase(name), 2 * math.pi) for name in gb.meshes}



def excitations(gb: Gearbox, system: System) -> list[MeshExcitation]:
    """Every (mesh, harmonic) excitation of the gearbox, in deck order."""
    orders = mesh_orders(gb)
    phases = mesh_phases(gb)
    out = []
    for name, m in gb.meshes.items():
        mc = system.meshes[name]
        for hmc in m.ste:
            # e_r sin(r w t + Gamma_r + r Pi) = Re(-i e_r exp(i(Gamma_r + r Pi)) exp(i r w t))
            amp = -1j * hmc.amplitude * np.exp(1j * (hmc.phase + hmc.order * phases[name]))
            f = np.zeros(system.n_dof, dtype=complex)
            dofs, values = mc.force_vector(amp)
            f[dofs] = values
            out.append(MeshExcitation(name, hmc.order, orders[name] * hmc.order, amp, f))
    return out
