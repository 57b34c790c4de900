"""Out-of-plane compliance of a gear body (blank) held at its bore: the axial deflection of
the rim under a helical mesh's axial force, from a 3D FE model of the blank (scikit-fem,
triquadratic hexahedra), for the LTCA (``geardyn.contact.ltca``, ``body_axial``).

The body: the annulus from the bore to the root circle, as thick as the face width, all
degrees of freedom held on the bore (the gear sits on a rigid shaft, as in the plane
model ``geardyn.contact.compliance``). The teeth are not modelled: a tooth hands its
axial force to the rim as a uniform axial traction on the root cylinder over the tooth's
root arc (half a pitch wide, centred on the tooth) and the whole face width; the offset
of the force above the root circle (a dishing moment) is left out. The compliance
c(d) (m/N) is the mean axial displacement over the arc of the tooth d pitches away per
newton on tooth 0 (energy-conjugate: the same traction patch reads and loads).

A helical flank moved axially by w moves along the transverse line of action by
w tan(beta_b), and a transverse load P carries the axial force P tan(beta_b), so each body
adds tan(beta_b)^2 c(d) to the LTCA's compliance between contacts on teeth d apart,
uniform along the face (the rim's axial displacement is taken as its face mean).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

CACHE_VERSION = 2  # 2: stiffness fully integrated
OFFSETS = 3  # teeth 0, 1, 2 pitches away


@dataclass(frozen=True)
class Blank:
    """What the blank model depends on (SI)."""

    teeth: int
    bore_radius: float
    root_radius: float
    face_width: float
    E: float
    nu: float

    def key(self, refine: int) -> str:
        payload = json.dumps({**asdict(self), "refine": refine, "v": CACHE_VERSION},
                             sort_keys=True)
        return hashlib.sha256(payload.encode()).hexdigest()[:20]


def _theta_grid(z: int, refine: int) -> np.ndarray:
    """Angles of the element boundaries (rad, from tooth 0's centre): a pitch/4 spacing
    over the loaded teeth (-(OFFSETS + 0.5) to +(OFFSETS + 0.5) pitches) so the half-pitch
    arcs fall on element faces, coarser (about 15 deg / refine) around the rest."""
    p = 2 * math.pi / z
    half = (OFFSETS + 0.5) * p
    n_fine = int(round(2 * half / (p / (4 * refine))))
    fine = np.linspace(-half, half, n_fine + 1)
    rest = 2 * math.pi - 2 * half
    n_coarse = max(4, int(math.ceil(rest / math.radians(15.0 / refine))))
    coarse = half + rest * np.arange(1, n_coarse) / n_coarse
    return np.concatenate([fine, coarse])  # the last boundary (half + rest) is -half again


def _blank_mesh(bl: Blank, refine: int, nz: int | None = None, nr: int | None = None,
                graded: bool = False):
    """The blank's hexahedral mesh (skfem MeshHex): a tensor grid in (r, theta, z) closed
    in theta (``_theta_grid``), ``nr`` elements bore to root (default 4 refine) and ``nz``
    along the face (default 4 refine). ``graded``: the radial element boundaries at
    r_h + (r_r - r_h) (1 - (1 - s)^2), s evenly spaced, so that the elements shrink towards
    the root circle, where a load on one face strip has its near field (the outermost of
    five: 4 % of the wall)."""
    from skfem import MeshHex

    th = _theta_grid(bl.teeth, refine)
    nt = len(th)
    r = np.linspace(bl.bore_radius, bl.root_radius, (nr or 4 * refine) + 1)
    if graded:
        s = 1.0 - (1.0 - np.linspace(0.0, 1.0, len(r))) ** 2
        r = bl.bore_radius + (bl.root_radius - bl.bore_radius) * s
        r[-1] = bl.root_radius
    zz = np.linspace(0.0, bl.face_width, (nz or 4 * refine) + 1)
    # tensor grid in (r, theta, z), theta closed on itself: index nt is index 0
    tt = np.arange(nt + 1)
    m0 = MeshHex.init_tensor(r, tt.astype(float), zz)
    R, T, Z = m0.p
    ti = np.rint(T).astype(int)
    keep = ti < nt
    new_id = np.full(m0.p.shape[1], -1)
    new_id[keep] = np.arange(keep.sum())
    # nodes at index nt map onto index 0 with the same (r, z)
    key0 = {(round(float(a), 15), round(float(c), 15)): i
            for i, (a, b, c) in enumerate(zip(R, ti, Z, strict=True)) if b == 0}
    for i in np.flatnonzero(~keep):
        new_id[i] = new_id[key0[(round(float(R[i]), 15), round(float(Z[i]), 15))]]
    ang = th[ti[keep]]
    p = np.stack([R[keep] * np.cos(ang), R[keep] * np.sin(ang), Z[keep]])
    return MeshHex(p, new_id[m0.t]), zz


def _on_surface(mesh, sel) -> np.ndarray:
    """The boundary facets of ``mesh`` whose midpoints satisfy ``sel`` (an interior facet
    near the root circle, as a radially graded mesh has, is never loaded)."""
    return np.intersect1d(mesh.facets_satisfying(sel), mesh.boundary_facets())


def _held_solver(bl: Blank, mesh):
    """(basis, solve): the quadratic vector basis of ``mesh`` and a solver of K u = f
    with every DOF on the bore held."""
    import scipy.sparse.linalg as sla
    from skfem import Basis, ElementHex2, ElementVector, condense

    from .elasticity import isotropic_stiffness

    # full integration of the 27-node hexahedra (3 x 3 x 3 Gauss points): the 2 x 2 x 2
    # rule leaves spurious zero-energy modes that a load varying along the face excites
    basis = Basis(mesh, ElementVector(ElementHex2()), intorder=5)
    K = isotropic_stiffness(basis, bl.E, bl.nu)
    bore = mesh.facets_satisfying(lambda x: np.hypot(x[0], x[1]) < bl.bore_radius * (1 + 1e-9))
    fixed = basis.get_dofs(bore).all()
    free = np.setdiff1d(np.arange(basis.N), fixed)
    lu = sla.splu(condense(K, D=fixed, expand=False).tocsc(), permc_spec='MMD_AT_PLUS_A')

    def solve(F: np.ndarray) -> np.ndarray:
        U = np.zeros(F.shape)
        U[free] = lu.solve(F[free])
        return U

    return basis, solve


def _solve(bl: Blank, refine: int, ring: bool = False) -> np.ndarray:
    """c(d) of ``axial_compliance``; ``ring``: instead, the mean axial displacement of the
    whole root cylinder per newton spread uniformly over it (the axisymmetric check)."""
    from skfem import ElementHex2, ElementVector, FacetBasis, LinearForm, asm

    mesh, _ = _blank_mesh(bl, refine)
    basis, solve = _held_solver(bl, mesh)
    pitch = 2 * math.pi / bl.teeth

    def patch(d: int):
        c = d * pitch

        def sel(x):
            rr = np.hypot(x[0], x[1])
            a = np.angle(np.exp(1j * (np.arctan2(x[1], x[0]) - c)))
            # facet midpoints lie inside the circle by the chord's sagitta (< 2 %)
            return (rr > bl.root_radius * 0.98) & (ring | (np.abs(a) < pitch / 4 + 1e-12))
        return _on_surface(mesh, sel)

    forms = []
    for d in range(1 if ring else OFFSETS):
        fb = FacetBasis(mesh, ElementVector(ElementHex2()), facets=patch(d), intorder=3)
        area = (2 * math.pi if ring else pitch / 2) * bl.root_radius * bl.face_width
        forms.append(asm(LinearForm(lambda v, _w: v[2]), fb) / area)  # 1 N axially
    U = solve(forms[0])
    return np.array([float(f @ U) for f in forms])


def tangential_face_influence(bl: Blank, slices: int, refine: int = 1,
                              ring: bool = False, read_on: tuple[int, ...] = (0,)
                              ) -> np.ndarray:
    """u[i, j] (m/N): the mean tangential displacement (along e_theta, counter-clockwise)
    of tooth 0's root arc over face strip i per newton of tangential traction spread over
    the same arc on strip j, the face cut into ``slices`` equal strips (one element
    each), the bore held (3D FE, as ``axial_compliance``). Symmetric (reciprocity); the
    blank's response along the face to a tooth's tangential load, for spreading the
    blank's share of the plane compliance along the face (0006: a diagnostic so far).
    ``ring``: the whole root circumference instead of tooth 0's arc (the closed-form check:
    a uniform traction is the torsion of an annulus, Lame's solution). ``read_on``: the
    teeth whose arcs are read (d pitches counter-clockwise from tooth 0; the load stays on
    tooth 0); more than one: an array (len(read_on), slices, slices), one u per tooth.

    >>> u = tangential_face_influence(Blank(20, 0.01, 0.02, 0.01, 2.1e11, 0.3), 3, 1)
    >>> bool(np.allclose(u, u.T, rtol=1e-6)) and bool(u[1, 1] > u[0, 2] > 0)
    True
    """
    mesh, zz = _blank_mesh(bl, refine, nz=int(slices), nr=3 * refine)
    _, solve = _held_solver(bl, mesh)
    pitch = 2 * math.pi / bl.teeth
    arc = 2 * math.pi if ring else pitch / 2
    half = None if ring else pitch / 4

    def loads(d: int) -> np.ndarray:
        return _strip_loads(bl, mesh, zz, d, half, ((_tangential, arc * bl.root_radius),),
                            intorder=3)[0]

    F = loads(0)
    U = solve(F)
    u = np.stack([(F if d == 0 else loads(d)).T @ U for d in read_on])
    return u[0] if len(read_on) == 1 else u


def _tangential(v, w):
    """Linear-form kernel of a unit traction along e_theta (counter-clockwise)."""
    a = np.arctan2(w.x[1], w.x[0])
    return -np.sin(a) * v[0] + np.cos(a) * v[1]


def _couple(v, w):
    """Linear-form kernel of a traction along tooth 0's axis (+x), linear in y."""
    return v[0] * w.x[1]


def _strip_loads(bl: Blank, mesh, zz: np.ndarray, d: int, half_arc: float | None,
                 forms: tuple, intorder: int) -> list[np.ndarray]:
    """Per (kernel, size) of ``forms``: the (n_dof, strips) load vectors of the kernel over
    tooth d's root arc (angles within ``half_arc`` of d pitches; None: the whole circle)
    on each face strip zz[j]..zz[j + 1], divided by size times the strip's width (size:
    the arc length for a unit force, the chord's second moment for a unit couple)."""
    from skfem import ElementHex2, ElementVector, FacetBasis, LinearForm, asm

    pitch = 2 * math.pi / bl.teeth
    out: list[list[np.ndarray]] = [[] for _ in forms]
    for j in range(len(zz) - 1):
        z0, z1 = zz[j], zz[j + 1]

        def sel(x, z0=z0, z1=z1):
            rr = np.hypot(x[0], x[1])
            a = np.angle(np.exp(1j * (np.arctan2(x[1], x[0]) - d * pitch)))
            on_arc = True if half_arc is None else np.abs(a) < half_arc + 1e-12
            return (rr > bl.root_radius * 0.98) & on_arc & (x[2] > z0) & (x[2] < z1)
        fb = FacetBasis(mesh, ElementVector(ElementHex2()), facets=_on_surface(mesh, sel),
                        intorder=intorder)
        for k, (kernel, size) in enumerate(forms):
            out[k].append(asm(LinearForm(kernel), fb) / (size * (z1 - z0)))
    return [np.stack(o, axis=1) for o in out]


def _cached(name: str, key: str, compute, cache: bool | str | Path, what: str) -> np.ndarray:
    """``compute()`` (an array), kept on disk as ``name-key.npz`` in the cache folder
    ($GEARDYN_CACHE or ~/.cache/geardyn, or the folder ``cache``; False: not cached)."""
    from ..files import cached_arrays

    return cached_arrays(f"{name}-{key}.npz", lambda: {"c": compute()}, cache,
                         f"{what} (3D finite elements)")["c"]


def axial_compliance(bl: Blank, refine: int = 1,
                     cache: bool | str | Path = True) -> np.ndarray:
    """c(d), d = 0..OFFSETS-1 (m/N): mean axial displacement of tooth d's root arc per
    newton of axial force on tooth 0; cached on disk like ``geardyn.contact.compliance``."""
    return _cached("blank", bl.key(refine), lambda: _solve(bl, refine), cache,
                   f"gear body axial compliance ({bl.teeth} teeth)")


def face_spread_matrix(bl: Blank, slices: int, refine: int = 1,
                       cache: bool | str | Path = True) -> np.ndarray:
    """S (slices x slices): the blank's along-face shape of its response to a tooth's
    tangential root traction read on the same tooth (``face_spread_matrices``' S[0])."""
    return face_spread_matrices(bl, slices, refine, cache)[0]


def _sinkhorn_symmetric(u: np.ndarray) -> np.ndarray:
    """D u D with D diagonal such that every row sums to one (u symmetric, positive)."""
    d = 1.0 / np.sqrt(u.sum(axis=1))
    for _ in range(10000):
        d = np.sqrt(d / (u @ d))
        if np.abs(d * (u @ d) - 1.0).max() < 1e-14:
            break
    return d[:, None] * u * d[None, :]


def face_spread_matrices(bl: Blank, slices: int, refine: int = 1,
                         cache: bool | str | Path = True) -> np.ndarray:
    """S[d] (OFFSETS x slices x slices), d = 0 .. OFFSETS - 1: the blank's along-face shape
    of its response to a tangential root traction on tooth 0 read on tooth d's arc
    (``root_face_influence``'s tt, on its radially graded mesh), each scaled symmetrically,
    S = D u D with D diagonal, so that every row sums to one (a load uniform along the face
    keeps the plane model's value exactly) and S stays symmetric (reciprocity; the
    symmetric Sinkhorn-Knopp iteration, which converges for a positive matrix). The LTCA's
    ``body_spread = "3d"`` spreads the blank's share of the plane compliance between
    contacts on teeth d apart with S[d] (teeth further apart: the last), except the parts
    of a tooth's share on itself that come from its root couple (``root_spread_matrices``).
    Thesis pinion, 15 slices: the middle row peaks at 0.16 on its own strip for d = 0,
    0.085 for d = 1, flat for d = 2 (0.069). Cached on disk like ``axial_compliance``."""
    return _face_shapes(bl, slices, refine, cache)[:OFFSETS]


def root_face_influence(bl: Blank, slices: int, refine: int = 1,
                        read_on: tuple[int, ...] = (0,)) -> tuple[np.ndarray, np.ndarray,
                                                                 np.ndarray]:
    """(tt, tm, mm): the blank's response along the face (bore held, as
    ``axial_compliance``) to the two parts of a tooth's root resultant on tooth 0's root arc
    over face strip j, read by their conjugate means over strip i: t, a tangential force
    (a uniform tangential traction over the arc, 1 N; read: the mean tangential
    displacement, m) and m, a couple about the arc's middle (a traction along the tooth's
    axis, linear across the arc's chord, no net force, 1 N m; read: the conjugate
    rotation, rad). The arc is the tooth's whole pitch on the root circle: where the plane
    model's tooth column meets its body annulus (``compliance.build_mesh``), i.e. where
    the blank whose share these shapes spread is loaded (the plane interface forces'
    equivalent uniform width: 0.8-1.0 of the pitch for the force, 0.76-0.86 for the
    couple where it matters; 0006, "The blank share's couple").

    tt (len(read_on), slices, slices): read on the arcs of the teeth d = read_on pitches
    away (the load stays on tooth 0); tm: the tangential reading on tooth 0 under the
    couple (reciprocity: the couple's reading under the force is its transpose); mm: the
    couple's on tooth 0. Mesh: ``_blank_mesh`` with one element per strip along the face
    and 5 refine elements bore to root graded towards the root circle (the near field of
    a one-strip load: shapes within 2 % of a mesh twice as fine round the circumference or
    with 8 radial elements). The couple's response stays near its strip (the rim's local
    tilt under the tooth), the force's spreads over the face (the blank's torsion).

    >>> tt, tm, mm = root_face_influence(Blank(20, 0.01, 0.02, 0.01, 2.1e11, 0.3), 3, 1)
    >>> bool(mm[1, 1] > 0) and bool(mm[0, 2] / mm[1, 1] < tt[0, 0, 2] / tt[0, 1, 1])
    True
    """
    mesh, zz = _blank_mesh(bl, refine, nz=int(slices), nr=5 * refine, graded=True)
    _, solve = _held_solver(bl, mesh)
    pitch = 2 * math.pi / bl.teeth
    half = bl.root_radius * math.sin(pitch / 2)  # half chord of the arc (one pitch)
    inertia = 2.0 * half**3 / 3.0  # of the chord, per m of face: int y^2 dy
    force = (_tangential, pitch * bl.root_radius)
    Ft, Fm = _strip_loads(bl, mesh, zz, 0, pitch / 2, (force, (_couple, inertia)), intorder=4)
    Ut, Um = solve(Ft), solve(Fm)
    tt = np.stack([(Ft if d == 0 else
                    _strip_loads(bl, mesh, zz, d, pitch / 2, (force,), intorder=4)[0]).T @ Ut
                   for d in read_on])
    return tt, Ft.T @ Um, Fm.T @ Um


def root_spread_matrices(bl: Blank, slices: int, refine: int = 1,
                         cache: bool | str | Path = True) -> np.ndarray:
    """S[k] (k = 0, 1, 2; slices x slices): the along-face shapes of ``root_face_influence``'s
    force (tt, S[0] = ``face_spread_matrix``), force-couple (tm, symmetrised, by magnitude)
    and couple (mm) responses on the loaded tooth, each scaled symmetrically so that every
    row sums to one (as ``face_spread_matrices``). The LTCA's ``body_spread = "3d"``
    spreads the parts of a tooth's blank share on itself that come from its root couple
    with S[1] and S[2]. Thesis pinion, 15 slices, middle row, neighbour / own strip: 0.63
    (force), 0.41 (couple). Cached on disk like ``axial_compliance``."""
    return _face_shapes(bl, slices, refine, cache)[[0, OFFSETS, OFFSETS + 1]]


def _face_shapes(bl: Blank, slices: int, refine: int, cache: bool | str | Path) -> np.ndarray:
    """(OFFSETS + 2, slices, slices): the force's shapes S_tt[d] for d = 0 .. OFFSETS - 1,
    then the force-couple's and the couple's on the loaded tooth (one 3D solve)."""
    def compute() -> np.ndarray:
        tt, tm, mm = root_face_influence(bl, slices, refine, read_on=tuple(range(OFFSETS)))
        return np.stack([_sinkhorn_symmetric(0.5 * np.abs(x + x.T))
                         for x in (*tt, tm, mm)])

    return _cached("blankshapes", f"{bl.key(refine)}-{int(slices)}-graded-pitch", compute,
                   cache, f"gear body face spread ({bl.teeth} teeth, {int(slices)} slices)")
