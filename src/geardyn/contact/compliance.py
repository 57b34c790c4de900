"""Tooth and gear-body compliance as influence coefficients, from a 2D FE model of the
whole transverse section (scikit-fem, plane strain, quadratic quadrilaterals).

The gear is one structured mesh: a body annulus from the bore to the root circle and one
column of elements per tooth from the root circle to the tip, conforming along the root
circle. The bore is held (the gear sits on a rigid shaft): compliances are hub-to-hub.
A unit line load (1 N per m of face width) along the line of action (tangent to the base
circle) on the loaded flank of tooth ``k`` at radius r_j gives, at every other loaded
radius r_i of every loaded tooth, the displacement along the line of action of the
tooth's centre-line point at that radius (Weber's reference point: the local flattening
between the flank and the centre line is added analytically by the LTCA, which keeps the
result free of the point-load singularity), and the rotation of the root circle (so the
body twist can be removed for a teeth-only stiffness).

Results are cached on disk by a hash of everything they depend on (explicit: the
``cache`` argument, default folder $GEARDYN_CACHE or ~/.cache/geardyn).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..gears.geometry import GearGeometry

CACHE_VERSION = 3


@dataclass(frozen=True)
class GearSection:
    """What the transverse FE model of a gear depends on (SI units)."""

    teeth: int
    base_radius: float
    tip_radius: float
    root_radius: float
    form_radius: float  # start of the involute (top of the fillet)
    bore_radius: float
    E: float
    nu: float
    # generated tooth form: half angle psi (rad) of the tooth at radius r (m), from the
    # root circle to the tip (trochoidal fillet + involute, geardyn.gears.profile)
    profile_r: tuple[float, ...]
    profile_psi: tuple[float, ...]
    # the body annulus' (bore to root circle) Young's modulus is body_factor x E, the
    # teeth keep E: 1 for one material; large for a rigid blank (a diagnostic that
    # separates the blank's share of the compliance from the teeth's)
    body_factor: float = 1.0

    def key(self, refine: int) -> str:
        d = asdict(self)
        if d["body_factor"] == 1.0:  # the key of a section before the factor existed
            del d["body_factor"]
        payload = json.dumps({**d, "refine": refine, "v": CACHE_VERSION}, sort_keys=True)
        return hashlib.sha256(payload.encode()).hexdigest()[:20]


def section_of(geo: GearGeometry, bore_radius: float, E: float, nu: float) -> GearSection:
    """The transverse section of a gear: tip, root and form radii from its basic rack and
    profile shift (geardyn.gears.geometry, ISO 21771)."""
    from ..gears.profile import tooth_profile

    ra, rf = geo.tip_radius, geo.root_radius
    rform = min(max(geo.form_radius, geo.base_radius * 1.0001, rf + 0.15 * (ra - rf)),
                ra - 0.3 * (ra - rf))
    prof = tooth_profile(geo)
    above = prof.radius > prof.r_root * (1 + 1e-9)  # fillet and involute (root land dropped)
    r, psi = prof.radius[above], np.arctan2(prof.x[above], prof.y[above])
    order = np.argsort(r)
    return GearSection(geo.teeth, geo.base_radius, ra, rf, rform, bore_radius, E, nu,
                       tuple(np.round(r[order], 12).tolist()),
                       tuple(np.round(psi[order], 12).tolist()))


def half_angle(sec: GearSection, r: np.ndarray) -> np.ndarray:
    """Half angle of the tooth at radius r from the root circle to the tip, from the
    generated profile (trochoidal fillet and involute), with the full half pitch pi/z on the
    root circle itself (the root land closes the first element row)."""
    r = np.asarray(r, dtype=float)
    psi = np.interp(r, sec.profile_r, sec.profile_psi)
    return np.where(r <= sec.root_radius * (1 + 1e-9), math.pi / sec.teeth, psi)


@dataclass
class GearMesh:
    """Structured quad mesh of the whole section, with the node sets the LTCA needs."""

    points: np.ndarray  # (2, n)
    cells: np.ndarray  # (4, m)
    bore: np.ndarray  # vertex ids on the bore
    root: np.ndarray  # vertex ids on the root circle (body/teeth interface)
    radii: np.ndarray  # (n_rows,) radii of the tooth rows, root to tip
    flank: dict[int, np.ndarray]  # tooth offset -> vertex id per row on the loaded flank
    centre: dict[int, np.ndarray]  # tooth offset -> vertex id per row on the centre line
    body_cells: int = 0  # the first body_cells cells are the body annulus


def build_mesh(sec: GearSection, refine: int = 1, loaded=(-1, 0, 1)) -> GearMesh:
    """Mesh of the whole gear. Tooth 0 has its axis along +y; tooth offset k is rotated by
    k * 2 pi / z (counter-clockwise). The loaded flank is the one at +x of tooth 0
    (mirror symmetry makes the other flank identical)."""
    z = sec.teeth
    na = 8 * refine  # elements across one pitch at the root
    nt = 12 * refine  # rows from root to tip
    nb = max(4, int(round(6 * refine * math.log(sec.root_radius / sec.bore_radius) / 0.5 + 2)))
    pitch = 2 * math.pi / z
    # angular grid on the root circle: z * na nodes, tooth k centred at 90 deg + k pitch
    n_ang = z * na
    ang = math.pi / 2 + pitch * (np.arange(n_ang) / na - 0.5)  # starts at tooth 0's left space
    # body rows: geometric grading from bore to root
    rb_rows = sec.bore_radius * (sec.root_radius / sec.bore_radius) ** (np.arange(nb + 1) / nb)
    pts = [np.stack([r * np.cos(ang), r * np.sin(ang)]) for r in rb_rows]
    body_ids = np.arange((nb + 1) * n_ang).reshape(nb + 1, n_ang)
    points = np.concatenate(pts, axis=1)
    cell_blocks = []
    for i in range(nb):
        a, b = body_ids[i], body_ids[i + 1]
        cell_blocks.append(np.stack([a, np.roll(a, -1), np.roll(b, -1), b]))
    # tooth rows: radii from root to tip, denser near the root
    eta = np.linspace(0.0, 1.0, nt + 1)
    radii = sec.root_radius + (sec.tip_radius - sec.root_radius) * (eta ** 1.3)
    psi = half_angle(sec, radii)
    xi = np.linspace(-1.0, 1.0, na + 1)
    n0 = points.shape[1]
    flank, centre = {}, {}
    tooth_pts = []
    next_id = n0
    for k in range(z):
        phi_k = math.pi / 2 + k * pitch
        ids = np.empty((nt + 1, na + 1), dtype=int)
        ids[0] = body_ids[nb][(k * na + na - np.arange(na + 1)) % n_ang]
        for row in range(1, nt + 1):
            th = phi_k - xi * psi[row]  # xi = +1 -> smaller angle -> +x side for tooth 0
            tooth_pts.append(np.stack([radii[row] * np.cos(th), radii[row] * np.sin(th)]))
            ids[row] = next_id + np.arange(na + 1)
            next_id += na + 1
        for row in range(nt):
            for j in range(na):
                # counter-clockwise: xi increases clockwise, so go j+1 -> j
                cell_blocks.append(np.array([[ids[row, j + 1]], [ids[row, j]],
                                             [ids[row + 1, j]], [ids[row + 1, j + 1]]]))
        off = k if k <= z // 2 else k - z
        if off in loaded:
            flank[off] = ids[:, -1]
            centre[off] = ids[:, na // 2]
    points = np.concatenate([points, *tooth_pts], axis=1)
    cells = np.concatenate(cell_blocks, axis=1)
    # counter-clockwise vertex order (positive signed area) for every cell
    x, y = points[0][cells], points[1][cells]
    area = 0.5 * ((x * np.roll(y, -1, axis=0)) - (np.roll(x, -1, axis=0) * y)).sum(axis=0)
    cells[:, area < 0] = cells[::-1, area < 0]
    return GearMesh(points, cells, body_ids[0], body_ids[nb], radii, flank, centre,
                    nb * n_ang)


@dataclass
class Influence:
    """Influence coefficients of one gear, per unit face width (plane strain).

    radii: (n_r,) radii of the loaded flank rows; offsets: loaded tooth offsets;
    C[a, i, b, j]: displacement along the line of action (m) of tooth offsets[a]'s centre
    line at radii[i] for a unit line load (N/m) on tooth offsets[b] at radii[j];
    theta_root[b, j]: rotation of the root circle (rad) for that load;
    h[i]: distance from the flank point to the centre-line point (m), for Weber's term.
    """

    section: GearSection
    radii: np.ndarray
    offsets: tuple[int, ...]
    C: np.ndarray
    theta_root: np.ndarray
    h: np.ndarray
    n_dof: int


def _solve(sec: GearSection, refine: int) -> Influence:
    import scipy.sparse.linalg as sla
    from skfem import Basis, ElementQuad2, ElementVector, MeshQuad, condense

    from .elasticity import isotropic_stiffness

    gm = build_mesh(sec, refine)
    mesh = MeshQuad(gm.points, gm.cells)
    elem = ElementVector(ElementQuad2())
    basis = Basis(mesh, elem, intorder=4)
    if sec.body_factor == 1.0:  # plane strain
        K = isotropic_stiffness(basis, sec.E, sec.nu)
    else:  # teeth at E, the body annulus at body_factor E (same DOF numbering)
        cells = np.arange(mesh.t.shape[1])
        body = Basis(mesh, elem, intorder=4, elements=cells[:gm.body_cells])
        teeth = Basis(mesh, elem, intorder=4, elements=cells[gm.body_cells:])
        K = (isotropic_stiffness(teeth, sec.E, sec.nu)
             + sec.body_factor * isotropic_stiffness(body, sec.E, sec.nu))
    fixed = basis.nodal_dofs[:, gm.bore].ravel()
    free = np.setdiff1d(np.arange(basis.N), fixed)
    Kf = condense(K, D=fixed, expand=False)
    lu = sla.splu(Kf.tocsc())
    offsets = tuple(sorted(gm.flank))
    pitch = 2 * math.pi / sec.teeth
    rows = np.arange(len(gm.radii))
    rb = sec.base_radius

    def loa_dir(off: int, r: np.ndarray) -> np.ndarray:
        """Unit direction of the line of action pushing into the +x flank at radius r:
        tangent to the base circle, in the frame of tooth ``off``."""
        ar = np.arccos(np.clip(rb / r, -1, 1))
        # flank point angle from the tooth axis: psi(r) clockwise; the involute normal is
        # rotated from the radial direction by alpha_r; load pushes into the tooth
        psi = half_angle(sec, r)
        th = math.pi / 2 + off * pitch - psi
        radial = np.stack([np.cos(th), np.sin(th)])
        tang = np.stack([np.sin(th), -np.cos(th)])  # clockwise tangent
        n_out = np.cos(ar) * tang + np.sin(ar) * radial
        return -n_out

    n_r = len(rows)
    F = np.zeros((basis.N, len(offsets) * n_r))
    dirs = {o: loa_dir(o, gm.radii) for o in offsets}
    for b, o in enumerate(offsets):
        for j in rows:
            v = gm.flank[o][j]
            F[basis.nodal_dofs[:, v], b * n_r + j] = dirs[o][:, j]
    U = np.zeros_like(F)
    U[free] = lu.solve(F[free])
    C = np.zeros((len(offsets), n_r, len(offsets), n_r))
    for a, o in enumerate(offsets):
        ux = U[basis.nodal_dofs[0, gm.centre[o]]]
        uy = U[basis.nodal_dofs[1, gm.centre[o]]]
        d = dirs[o]
        C[a] = (ux * d[0][:, None] + uy * d[1][:, None]).reshape(n_r, len(offsets), n_r)
    # root-circle rotation: mean tangential displacement / radius over the root nodes
    p = gm.points[:, gm.root]
    t_hat = np.stack([-p[1], p[0]]) / np.hypot(p[0], p[1])
    ut = U[basis.nodal_dofs[0, gm.root]] * t_hat[0][:, None] + \
        U[basis.nodal_dofs[1, gm.root]] * t_hat[1][:, None]
    theta = (ut.mean(axis=0) / sec.root_radius).reshape(len(offsets), n_r)
    fl = gm.points[:, gm.flank[0]]
    ce = gm.points[:, gm.centre[0]]
    h = np.hypot(*(fl - ce))
    return Influence(sec, gm.radii, offsets, C, theta, h, basis.N)


def influence(sec: GearSection, refine: int = 1, cache: bool | str | Path = True) -> Influence:
    """Influence coefficients of ``sec``; cached on disk by hash unless ``cache`` is False
    (a path chooses the cache folder)."""
    from ..files import cached_arrays

    def compute() -> dict:
        inf = _solve(sec, refine)
        return {"radii": inf.radii, "offsets": np.array(inf.offsets), "C": inf.C,
                "theta_root": inf.theta_root, "h": inf.h, "n_dof": np.array(inf.n_dof)}

    d = cached_arrays(f"compliance-{sec.key(refine)}.npz", compute, cache,
                      f"gear compliance ({sec.teeth} teeth, finite elements)")
    return Influence(sec, d["radii"], tuple(int(o) for o in d["offsets"]), d["C"],
                     d["theta_root"], d["h"], int(d["n_dof"]))
