"""Build the FE system of a validated Gearbox: nodes, elements, assembled matrices.

The builder places nodes (section divisions plus every gear and bearing position) and
creates one element object per physical part (``geardyn.fe.elements``): the Timoshenko
beams of each shaft, a rigid body per gear, a bearing per bearing (to the housing or to
another shaft), a mesh coupling per mesh. The elements own their matrices; the
assembler only sums them. Strain energy is split by element owner from the elements.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from ..conventions import Convention, get_convention
from ..gears.geometry import PairGeometry
from ..model.gearbox import Gearbox, ModelError
from ..model.layout import (
    POSITION_TOLERANCE,
    coupled_shafts,
    coupling_to_disk,
    mesh_pair_geometry,
    shaft_positions,
    torque_direction,
    train,
)
from .assemble import DofMap, ElementCache, assemble
from .beam import BeamSection, cowper_shear_constant
from .elements import (
    BearingElement,
    CouplingElement,
    Element,
    MeshElement,
    Output,
    RigidBodyElement,
    ShaftElements,
)
from .elements.mesh import MeshGeometry, dte_sign, line_of_action
from .rigid import gear_mass, rigid_body_mass

_SNAP = 1e-9  # relative: a position this close to a node is on it


@dataclass
class System:
    """The assembled FE model: sparse K, M (and C, G where elements have them), the DOF
    map and the elements they came from (``meshes``, ``bearings`` and ``couplings`` by
    name)."""

    K: sp.csr_matrix
    M: sp.csr_matrix
    dofmap: DofMap
    elements: list[Element] = field(default_factory=list)
    meshes: dict[str, MeshElement] = field(default_factory=dict)
    bearings: dict[str, BearingElement] = field(default_factory=dict)
    convention: Convention | None = None
    expected_rigid_modes: int = 0
    C: sp.csr_matrix | None = None  # viscous damping of the elements (bearings, meshes)
    couplings: dict[str, CouplingElement] = field(default_factory=dict)

    @property
    def n_dof(self) -> int:
        return self.dofmap.n_dof

    @cached_property
    def G(self) -> sp.csr_matrix | None:  # noqa: N802 - the textbook symbol
        """Gyroscopic matrix per rad/s of the input shaft (each element's G times its
        shaft's speed ratio), assembled when first asked for: analyses at rest (modes,
        forced response, studies) never need it. None: no spinning inertia."""
        return assemble(self.elements, self.n_dof, "G").G

    def spin_of_dof(self) -> np.ndarray:
        """Signed speed of each DOF's shaft per unit input speed (+ counter-clockwise)."""
        spin = {el.shaft: el.spin for el in self.elements if isinstance(el, ShaftElements)}
        for el in self.elements:  # a disk of its own turns at its coupled shaft's speed
            if el.name.startswith("disk:"):
                spin.setdefault(el.name.removeprefix("disk:"), el.spin)
        return np.repeat([spin.get(n.shaft, 0.0) for n in self.dofmap.nodes], 6)

    def outputs(self) -> list[Output]:
        """Every output the elements can report, in element order."""
        return [o for el in self.elements for o in el.outputs()]

    def strain_energies(self, shapes: np.ndarray) -> dict[str, np.ndarray]:
        """Strain energy 0.5 Re(phi^H K_e phi) of each element owner, per column of
        ``shapes`` (n_dof x n_modes, real or complex), summed over the owner's
        elements."""
        out: dict[str, np.ndarray] = {}
        for el in self.elements:
            k = el.K()
            if k is None:
                continue
            v = shapes[el.dofs()]  # (e, n, modes)
            e = 0.5 * np.einsum("eim,eij,ejm->m", np.conj(v), k, v).real
            out[el.name] = out.get(el.name, 0.0) + e
        return out

    def kinetic_energies(self, shapes: np.ndarray, owners: tuple[str, ...] = ("disk:",)
                         ) -> dict[str, np.ndarray]:
        """Kinetic energy 0.5 Re(phi^H M_e phi) per unit omega^2 of each element owner whose
        name starts with one of ``owners`` ('disk:motor', ...), per column of
        ``shapes``."""
        out: dict[str, np.ndarray] = {}
        for el in self.elements:
            if not el.name.startswith(owners) or (m := el.M()) is None:
                continue
            v = shapes[el.dofs()]
            e = 0.5 * np.einsum("eim,eij,ejm->m", np.conj(v), m, v).real
            out[el.name] = out.get(el.name, 0.0) + e
        return out


def _shaft_nodes(gb: Gearbox, shaft_name: str, cache: ElementCache | None = None
                 ) -> tuple[np.ndarray, dict[str, float]]:
    """Axial node coordinates along a shaft (from its start) and the resolved position of
    every gear and bearing on it. ``cache``: an ``ElementCache`` whose results by input
    (the shaft's sections and the nodes or positions of what sits on it) are used and
    extended."""
    shaft = gb.shafts[shaft_name]
    items: list[tuple[str, int | None, float | None]]
    items = [(f"gears.{g.name}", g.node, g.position) for g in gb.gears.values()
             if g.shaft == shaft_name]
    items += [(f"bearings.{b.name}", b.node, b.position) for b in gb.bearings.values()
              if b.shaft == shaft_name]
    items += [(f"disks.{d.name}", d.node, d.position) for d in gb.disks.values()
              if d.shaft == shaft_name]
    items += [(f"couplings.{c.name}", c.node, c.position) for c in gb.couplings.values()
              if c.shaft == shaft_name]
    items += [(f"points.{p.name}", p.node, p.position) for p in gb.points.values()
              if p.shaft == shaft_name]
    items += [(f"couplings.{c.name}.to", c.to_node, c.to_position)
              for c in gb.couplings.values()
              if c.to == shaft_name and not coupling_to_disk(gb, c)]
    items += [(f"bearings.{b.name}.outer", b.outer_node, b.outer_position)
              for b in gb.bearings.values() if b.outer == shaft_name]
    key = (shaft.sections, tuple(items))
    if cache is not None and key in cache.shaft_nodes:
        hit_nodes, hit_placed = cache.shaft_nodes[key]
        return hit_nodes, dict(hit_placed)
    z = [0.0]
    for sec in shaft.sections:
        z.extend(z[-1] + sec.length * (np.arange(1, sec.elements + 1) / sec.elements))
    base = np.array(z)
    tol = _SNAP * shaft.length
    # a part placed by ``node`` (1-based) or ``position`` (validation has checked that
    # exactly one is given)
    placed: dict[str, float] = {}
    for path, node, position in items:
        if node is not None:
            placed[path] = float(base[node - 1])
        elif position is not None:
            placed[path] = float(position)
    extra = [p for p in placed.values() if np.min(np.abs(base - p)) > tol]
    nodes = np.unique(np.concatenate([base, np.array(extra, dtype=float)]))
    # merge near-duplicates created by round-off
    keep = np.concatenate([[True], np.diff(nodes) > tol])
    nodes = nodes[keep]
    if cache is not None:
        nodes.flags.writeable = False  # shared by the builds that take it from the cache
        cache.shaft_nodes[key] = (nodes, dict(placed))
    return nodes, placed


def _shaft_elements(gb: Gearbox, name: str, zs: np.ndarray, ids: list[int],
                    conv: Convention, spin: float, make, cache: ElementCache | None
                    ) -> ShaftElements:
    """The beam elements of shaft ``name`` between its nodes ``zs`` (global nodes
    ``ids``, consecutive). With a ``cache``: the element made earlier from the same
    inputs, found by them directly (the shaft's sections, material and model options,
    its nodes, the tilt convention and its spin) without making the constructor's
    arguments first."""
    shaft = gb.shafts[name]
    key = None
    if cache is not None:
        key = (name, shaft.sections, gb.materials[shaft.material], gb.options,
               conv.beam_tilt_sign, spin, ids[0], len(ids), zs.tobytes())
        el = cache.shafts.get(key)
        if el is not None:
            return el
    el = make(ShaftElements, name, np.asarray(ids), np.diff(zs),
              _element_sections(gb, name, zs), gb.options.mass, conv.beam_tilt_sign, spin)
    if cache is not None:
        cache.shafts[key] = el
    return el


def _element_sections(gb: Gearbox, shaft_name: str, zs: np.ndarray) -> list[BeamSection]:
    """The beam section of each element between the nodes ``zs`` of a shaft: that of the
    deck section holding the element's midpoint (the first whose end is at or beyond
    it; the last beyond the shaft's end), equal sections as one object."""
    shaft = gb.shafts[shaft_name]
    ends = np.cumsum([sec.length for sec in shaft.sections])  # summed in order
    beams = [_beam_section(gb, shaft_name, sec) for sec in shaft.sections]
    at = np.searchsorted(ends, 0.5 * (zs[:-1] + zs[1:]), side="left")
    return _unique([beams[min(int(i), len(beams) - 1)] for i in at])


def _beam_section(gb: Gearbox, shaft_name: str, sec) -> BeamSection:
    mat = gb.materials[gb.shafts[shaft_name].material]
    sc = gb.options.shear_constant
    if sc == "cowper":
        sc = cowper_shear_constant(sec.outer_diameter, sec.inner_diameter, mat.nu)
    return BeamSection(sec.outer_diameter, sec.inner_diameter, mat.E, mat.G, mat.density, float(sc))


def _construct(cls, *args):
    return cls(*args)


def _mesh_element(gb: Gearbox, conv: Convention, name: str, dm: DofMap, states,
                  pg: PairGeometry, make=_construct) -> MeshElement:
    """The mesh coupling of mesh ``name`` (``pg``: its pair geometry)."""
    mesh = gb.meshes[name]
    gi, gj = gb.gears[mesh.gears[0]], gb.gears[mesh.gears[1]]
    ni, nj = dm.aliases[gi.name], dm.aliases[gj.name]
    rb = (gi.geometry.base_radius, gj.geometry.base_radius)
    geo = MeshGeometry(
        mesh.alpha, pg.working_pressure_angle, pg.working_pitch_radius_1, rb,
        gi.geometry.helix_angle, gi.geometry.base_helix_angle, gi.geometry.hand,
        gj.geometry.hand, torque_direction(gb, name, states) > 0,
        (dm.nodes[ni].xyz, dm.nodes[nj].xyz))
    h = line_of_action(geo, conv)
    face = None
    if mesh.face is not None:
        from .elements.mesh import face_tilt_vector

        face = (mesh.face[0], mesh.face[1], face_tilt_vector(h, conv.beam_tilt_sign))
    return make(MeshElement, name, mesh.gears, (ni, nj), h, mesh.stiffness,
                rb, mesh.damping, dte_sign(geo, conv), face)


def expected_rigid_modes(gb: Gearbox, cache: ElementCache | None = None) -> int:
    """Rigid-body modes the physics allows: one rotation per group of shafts turning
    together (linked by meshes, or by bearings or couplings between shafts with torsional
    stiffness) that no grounded bearing or coupling restrains in torsion (a motor held
    by its drive, a brake: a coupling to the housing). ``cache``: an ``ElementCache``
    whose counts by topology are used and extended."""
    links = [(gb.gears[m.gears[0]].shaft, gb.gears[m.gears[1]].shaft)
             for m in gb.meshes.values()]
    links += [(b.shaft, b.outer) for b in gb.bearings.values()
              if b.outer is not None and b.stiffness[5] * b.scale > 0]
    links += [(a, b) for name, a, b in coupled_shafts(gb) if gb.couplings[name].stiffness[5] > 0]
    grounded = [b.shaft for b in gb.bearings.values()
                if b.outer is None and b.stiffness[5] * b.scale > 0]
    grounded += [c.shaft for c in gb.couplings.values() if c.to is None and c.stiffness[5] > 0]
    key = (tuple(gb.shafts), tuple(links), tuple(grounded))
    if cache is not None and key in cache.rigid_modes:
        return cache.rigid_modes[key]
    from scipy.sparse.csgraph import connected_components

    index = {s: i for i, s in enumerate(gb.shafts)}
    rows = [index[a] for a, _ in links]
    cols = [index[b] for _, b in links]
    graph = sp.coo_matrix((np.ones(len(links)), (rows, cols)), shape=(len(index),) * 2)
    n, label = connected_components(graph, directed=False)
    count = n - len({label[index[s]] for s in grounded})
    if cache is not None:
        cache.rigid_modes[key] = count
    return count


def build_system(gb: Gearbox, cache: ElementCache | None = None) -> System:
    """The elements of a validated gearbox and their assembled K, M, C, G (SI units).

    ``cache``: elements and matrix sums shared with earlier builds (a study's variants,
    ``geardyn.fe.assemble.ElementCache``); None builds everything afresh."""
    make = cache.element if cache is not None else _construct
    conv = get_convention(gb.options.convention)
    states = train(gb)
    # each mesh's pair geometry, computed once in this build (layout, then mesh elements)
    pairs: dict[str, PairGeometry] = {}
    positions = shaft_positions(gb, states, pairs)
    dm = DofMap()
    per_shaft: dict[str, tuple[np.ndarray, list[int]]] = {}
    placed_all: dict[str, tuple[str, float]] = {}
    for name, shaft in gb.shafts.items():
        zs, placed = _shaft_nodes(gb, name, cache)
        x, y = positions[name]
        ids = [dm.add_node(name, i + 1, (x, y, shaft.z0 + z)) for i, z in enumerate(zs)]
        per_shaft[name] = (zs, ids)
        for path, p in placed.items():
            placed_all[path] = (name, p)

    own: dict[str, int] = {}  # a disk of its own (no shaft): a node at its coupling's end

    coords = {name: zs.tolist() for name, (zs, _) in per_shaft.items()}

    def node_at(path: str) -> int:
        """The shaft node nearest the part at ``path`` (the first of two as near)."""
        if path in own:
            return own[path]
        shaft, p = placed_all[path]
        zl, ids = coords[shaft], per_shaft[shaft][1]
        i = bisect.bisect_left(zl, p)  # zl ascending: the nearest is at i - 1 or i
        if i == len(zl) or (i > 0 and abs(zl[i - 1] - p) <= abs(zl[i] - p)):
            i -= 1
        return ids[i]

    carrier: dict[str, str | None] = {}  # shaft whose speed each disk turns at
    for d in gb.disks.values():
        carrier[d.name] = d.shaft
        if d.shaft is None:
            c = next(c for c in gb.couplings.values() if c.to == d.name)
            own[f"disks.{d.name}"] = dm.add_node(d.name, 1,
                                                 dm.nodes[node_at(f"couplings.{c.name}")].xyz)
            carrier[d.name] = c.shaft

    def spin(shaft: str | None) -> float:
        st = states.get(shaft) if shaft is not None else None
        return 0.0 if st is None else st.direction * st.speed_ratio

    for gear_name in gb.gears:
        dm.aliases[gear_name] = node_at(f"gears.{gear_name}")
    for disk_name in gb.disks:  # DOF names 'DISK:COMPONENT', like a gear's
        dm.aliases[disk_name] = node_at(f"disks.{disk_name}")
    for point_name in gb.points:  # 'POINT:COMPONENT'
        dm.aliases[point_name] = node_at(f"points.{point_name}")

    elements: list[Element] = []
    for name in gb.shafts:
        zs, ids = per_shaft[name]
        elements.append(_shaft_elements(gb, name, zs, ids, conv, spin(name), make, cache))
    for g in gb.gears.values():
        mat = gb.materials[g.material]
        hub = g.geometry.root_radius if g.integral else g.bore_radius  # integral: the rim
        mass = (gear_mass(mat.density, g.geometry.pitch_radius, hub,
                          g.geometry.face_width) if g.inertia is None
                else rigid_body_mass(*g.inertia))
        elements.append(make(RigidBodyElement, f"gear:{g.name}", dm.aliases[g.name], mass,
                             spin(g.shaft)))
    for d in gb.disks.values():
        elements.append(make(
            RigidBodyElement, f"disk:{d.name}", node_at(f"disks.{d.name}"),
            rigid_body_mass(d.mass, d.polar_inertia, d.diametral_inertia, d.offset,
                            conv.beam_tilt_sign), spin(carrier[d.name])))
    bearings = {}
    for b in gb.bearings.values():
        outer = None
        if b.outer is not None:
            outer = node_at(f"bearings.{b.name}.outer")
            _check_coaxial(b.name, dm.nodes[node_at(f"bearings.{b.name}")].xyz,
                           dm.nodes[outer].xyz)
        bearings[b.name] = make(BearingElement, b.name, node_at(f"bearings.{b.name}"), outer,
                                b.stiffness, b.scale, b.damping)
    elements.extend(bearings.values())
    meshes = {name: _mesh_element(gb, conv, name, dm, states,
                                  pairs.get(name) or mesh_pair_geometry(gb, name), make)
              for name in gb.meshes}
    elements.extend(meshes.values())
    couplings = {c.name: make(CouplingElement, c.name, node_at(f"couplings.{c.name}"),
                              _coupling_end(gb, c, dm, node_at), c.stiffness, c.damping)
                 for c in gb.couplings.values()}
    elements.extend(couplings.values())
    mats = assemble(elements, dm.n_dof, "KMC", cache)
    if mats.M.diagonal().min() <= 0.0:
        bad = dm.names()[int(np.argmin(mats.M.diagonal()))]
        raise ModelError("shafts", bad, "a model in which every DOF carries mass")
    return System(mats.K, mats.M, dm, elements, meshes, bearings, conv,
                  expected_rigid_modes(gb, cache), mats.C, couplings)


def _coupling_end(gb: Gearbox, c, dm: DofMap, node_at) -> int | None:
    """The global node of a coupling's second end (a shaft node, a disk's node), checked
    to coincide with the first end; None for a coupling to the housing."""
    if c.to is None:
        return None
    to_disk = coupling_to_disk(gb, c)
    b = node_at(f"disks.{c.to}" if to_disk else f"couplings.{c.name}.to")
    a = dm.nodes[node_at(f"couplings.{c.name}")].xyz
    xyz = dm.nodes[b].xyz
    gap = float(np.linalg.norm(np.subtract(a, xyz)))
    if gap > POSITION_TOLERANCE:
        field = f"couplings.{c.name}." + ("to" if to_disk else
                                          "to_node" if c.to_node else "to_position")
        value = c.to if to_disk else c.to_node or c.to_position
        raise ModelError(
            field, value,
            f"expected a coupling end (now at [{xyz[0]:.6g}, {xyz[1]:.6g}, {xyz[2]:.6g}] m) at the "
            f"point of its first end on shaft '{c.shaft}', "
            f"[{a[0]:.6g}, {a[1]:.6g}, {a[2]:.6g}] m (the two ends are {gap * 1e3:.6g} mm "
            "apart; a coupling joins coaxial shaft ends: check the shafts' position and z0)")
    return b


def _check_coaxial(name: str, inner: tuple[float, float, float],
                   outer: tuple[float, float, float]) -> None:
    """A bearing between two shafts joins two nodes at one point (within the layout's
    position tolerance): the shafts coaxial there and the axial positions equal."""
    gap = float(np.linalg.norm(np.subtract(inner, outer)))
    if gap > POSITION_TOLERANCE:
        raise ModelError(
            f"bearings.{name}.outer_position", [round(v, 9) for v in outer],
            f"a point on the outer shaft where the inner shaft's bearing node is, "
            f"[{inner[0]:.6g}, {inner[1]:.6g}, {inner[2]:.6g}] m (the two nodes are "
            f"{gap * 1e3:.6g} mm apart; shafts must be coaxial there: check the shafts' "
            f"position and z0)")


def _unique(sections: list[BeamSection]) -> list[BeamSection]:
    """Equal sections as one object, so that the shaft's elements share their matrices."""
    seen: dict[BeamSection, BeamSection] = {}
    return [seen.setdefault(s, s) for s in sections]
