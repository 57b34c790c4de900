"""Gear-train topology, shaft axis positions and kinematics.

The train is walked from the input shaft through the meshes (breadth first). Each
external mesh reverses the sense of rotation and of torque and scales speed by
-z_driver/z_driven. Shaft axes follow from the backlash-free working centre distance
and the centre-line angle alpha of each mesh (thesis sec. 3.3, alpha_ij).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass

from ..gears.geometry import GearGeometry, PairGeometry, pair_geometry
from .gearbox import Gearbox, ModelError

POSITION_TOLERANCE = 1e-6  # m: a deck position this far from the geometry is an error


@dataclass(frozen=True)
class ShaftState:
    """Kinematic state of a shaft relative to the input shaft."""

    speed_ratio: float  # shaft speed / input speed (magnitude)
    direction: int  # +1 rotates (and is torqued) ccw about +z, -1 cw
    torque: float  # transmitted torque magnitude, N m (no losses)
    depth: int  # meshes between this shaft and the input


def _coord(x: float) -> str:
    """A coordinate in m for a message, rounded to the nanometre (no 5.5e-18 for 0)."""
    return f"{round(x, 9) + 0.0:.6g}"


def _other(gearbox: Gearbox, mesh_name: str) -> tuple[str, str]:
    m = gearbox.meshes[mesh_name]
    return gearbox.gears[m.gears[0]].shaft, gearbox.gears[m.gears[1]].shaft


def coupling_to_disk(gearbox: Gearbox, coupling) -> bool:
    """Whether a coupling's ``to`` names a disk (no ``to_position``/``to_node``) rather
    than a shaft."""
    return (coupling.to in gearbox.disks and coupling.to_position is None
            and coupling.to_node is None)


def coupled_shafts(gearbox: Gearbox) -> list[tuple[str, str, str]]:
    """(coupling name, shaft, other shaft) of every coupling between two shafts (a coupling
    to a disk joins the disk's shaft); couplings to the housing and to a disk of its own
    (no shaft) are left out."""
    out = []
    for c in gearbox.couplings.values():
        if c.to is None:
            continue
        other = gearbox.disks[c.to].shaft if coupling_to_disk(gearbox, c) else c.to
        if other is not None:
            out.append((c.name, c.shaft, other))
    return out


def train(gearbox: Gearbox) -> Mapping[str, ShaftState]:
    """Speed ratio, direction and torque of every shaft reached from the input shaft
    (through meshes and through couplings, which pass speed, sense and torque unchanged),
    read-only: ``walk_train``'s result, kept on the Gearbox (``Gearbox.shaft_states``:
    a build, the model checks and the excitations all ask for it).

    Raises ModelError if a mesh lists its driven gear first or closes a loop whose
    kinematics disagree.
    """
    return gearbox.shaft_states


def walk_train(gearbox: Gearbox) -> dict[str, ShaftState]:
    """``train`` worked out: a walk over the meshes and couplings from the input shaft."""
    op = gearbox.operation
    states = {op.input_shaft: ShaftState(1.0, +1 if op.direction == "ccw" else -1, op.torque, 0)}
    frontier = [op.input_shaft]
    while frontier:
        nxt = []
        for shaft in frontier:
            for _, a, b in coupled_shafts(gearbox):
                if shaft in (a, b):
                    other = b if shaft == a else a
                    if other not in states:
                        st = states[shaft]
                        states[other] = ShaftState(st.speed_ratio, st.direction, st.torque,
                                                   st.depth + 1)
                        nxt.append(other)
            for name, mesh in gearbox.meshes.items():
                s_i, s_j = _other(gearbox, name)
                if shaft not in (s_i, s_j):
                    continue
                if s_j == shaft and s_i not in states:
                    raise ModelError(
                        f"meshes.{name}.gears", list(mesh.gears),
                        f"the driving gear first: '{mesh.gears[1]}' on shaft '{s_j}' is "
                        f"nearer the input shaft '{op.input_shaft}'",
                    )
                if s_i != shaft:
                    continue
                gi, gj = gearbox.gears[mesh.gears[0]], gearbox.gears[mesh.gears[1]]
                st = states[shaft]
                ratio = gi.geometry.teeth / gj.geometry.teeth
                new = ShaftState(st.speed_ratio * ratio, -st.direction, st.torque / ratio,
                                 st.depth + 1)
                if s_j in states:
                    old = states[s_j]
                    if not math.isclose(old.speed_ratio, new.speed_ratio, rel_tol=1e-9):
                        raise ModelError(
                            f"meshes.{name}", list(mesh.gears),
                            "a train whose loops agree in speed ratio",
                        )
                    continue
                states[s_j] = new
                nxt.append(s_j)
        frontier = nxt
    return states


def torque_direction(gearbox: Gearbox, mesh_name: str, states: Mapping[str, ShaftState]) -> int:
    """+1 if the torque on the mesh's driving gear is ccw (thesis T_i CCW), else -1."""
    mesh = gearbox.meshes[mesh_name]
    if mesh.torque_direction is not None:
        return +1 if mesh.torque_direction == "ccw" else -1
    return states[gearbox.gears[mesh.gears[0]].shaft].direction


def mesh_pair_geometry(gearbox: Gearbox, name: str) -> PairGeometry:
    """The backlash-free pair geometry of mesh ``name``'s two gears."""
    mesh = gearbox.meshes[name]
    gi, gj = gearbox.gears[mesh.gears[0]], gearbox.gears[mesh.gears[1]]
    return _pair(gi.geometry, gj.geometry)


@functools.lru_cache(maxsize=256)
def _pair(gi: GearGeometry, gj: GearGeometry) -> PairGeometry:
    """``pair_geometry`` of two gears: a pure function of their (immutable, hashable)
    geometry, kept for the last pairs (a build, the layout checks and a study's variants
    ask for the same pairs again)."""
    return pair_geometry(gi, gj)


def shaft_positions(gearbox: Gearbox, states: Mapping[str, ShaftState] | None = None,
                    pairs: dict[str, PairGeometry] | None = None
                    ) -> dict[str, tuple[float, float]]:
    """(x, y) of every shaft axis, m.

    The input shaft sits at its deck position or the origin; each mesh places its
    driven shaft at a_w (cos alpha, sin alpha) from the driving one. A shaft not reached
    by a mesh needs a position in the deck; one that is reached and also given must agree
    with the gear geometry within POSITION_TOLERANCE.

    ``pairs``: the pair geometry of each mesh by name, filled in here on first use (each
    mesh's is computed once, not once per pass), so that a caller can reuse them.
    """
    states = states if states is not None else train(gearbox)
    pairs = pairs if pairs is not None else {}

    def centre_distance(name: str) -> float:
        if name not in pairs:
            pairs[name] = mesh_pair_geometry(gearbox, name)
        return pairs[name].centre_distance

    inp = gearbox.shafts[gearbox.operation.input_shaft]
    pos: dict[str, tuple[float, float]] = {inp.name: inp.position or (0.0, 0.0)}
    order = sorted(states, key=lambda s: states[s].depth)
    for shaft in order:
        for _, a, b in coupled_shafts(gearbox):  # coupled shafts are coaxial
            if shaft in (a, b):
                other = b if shaft == a else a
                if other not in pos and gearbox.shafts[other].position is None:
                    pos[other] = pos[shaft]
        for name, mesh in gearbox.meshes.items():
            s_i, s_j = _other(gearbox, name)
            if s_i != shaft:
                continue
            aw = centre_distance(name)
            x0, y0 = pos[s_i]
            p = (x0 + aw * math.cos(mesh.alpha), y0 + aw * math.sin(mesh.alpha))
            if s_j in pos:
                if math.dist(pos[s_j], p) > POSITION_TOLERANCE:
                    raise ModelError(
                        f"meshes.{name}.alpha", math.degrees(mesh.alpha),
                        f"a centre-line angle that closes the loop (shaft '{s_j}' is "
                        f"already at {pos[s_j]})",
                    )
                continue
            given = gearbox.shafts[s_j].position
            if given is not None and math.dist(given, p) > POSITION_TOLERANCE:
                raise ModelError(
                    f"shafts.{s_j}.position", [round(v, 9) for v in given],
                    f"the position the gear geometry gives, [{_coord(p[0])}, {_coord(p[1])}] m "
                    f"(working centre distance {aw * 1e3:.6g} mm from shaft '{s_i}' "
                    f"at alpha = {math.degrees(mesh.alpha):.6g} deg in mesh '{name}')",
                )
            pos[s_j] = p
    for name, sh in gearbox.shafts.items():
        if name not in pos:
            if sh.position is None:
                raise ModelError(
                    f"shafts.{name}.position", None,
                    "an [x, y] position: this shaft is not reached by any mesh from the "
                    "input shaft",
                )
            pos[name] = sh.position
    # every mesh, including those of trains not driven from the input shaft, must sit at
    # its working centre distance and centre-line angle
    for name, mesh in gearbox.meshes.items():
        s_i, s_j = _other(gearbox, name)
        aw = centre_distance(name)
        x0, y0 = pos[s_i]
        p = (x0 + aw * math.cos(mesh.alpha), y0 + aw * math.sin(mesh.alpha))
        if math.dist(pos[s_j], p) > POSITION_TOLERANCE:
            raise ModelError(
                f"shafts.{s_j}.position", [round(v, 9) for v in pos[s_j]],
                f"the position the gear geometry gives, [{p[0]:.6g}, {p[1]:.6g}] m (working "
                f"centre distance {aw * 1e3:.6g} mm from shaft '{s_i}' at alpha = "
                f"{math.degrees(mesh.alpha):.6g} deg in mesh '{name}')",
            )
    return pos
