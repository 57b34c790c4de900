"""Loaded tooth contact analysis (LTCA) of a cylindrical gear pair: load sharing, static
transmission error (STE) and mesh stiffness over one mesh cycle.

Method (the influence-coefficient approach of LDP/CALYX-type tools, in a thin-slice form):
- the face width is cut into slices; each slice is a transverse section (a spur gear) set
  on the plane of action at its helix stagger z tan(beta_b);
- per slice and candidate tooth pair, the contact point lies on the line of action at
  distance s from the pinion's base tangent point T1. Candidates run from s_A - d to
  s_E + d: inside the nominal path [s_A, s_E] the unloaded gap is the flank modification;
  outside it a tip corner meets the mating flank with the gap of two curves tangent at
  the virtual contact point, g = L^2 (1/rho_1 + 1/rho_2) / 2 (L: arc length from the tip
  to that point), so that tip-corner contact before and after the path is included;
- tooth and body compliance: influence coefficients of each gear from a 2D FE model of
  the whole gear held at its bore (``geardyn.contact.compliance``), per unit face width,
  divided by the slice width; slices are not coupled to each other (thin-slice model)
  unless ``face_coupling`` asks for the face coupling of ``geardyn.contact.face``
  (docs/decisions/0006-face-coupling.md);
- local contact flattening: Weber's formula per body (Weber & Banaschek 1953),
  delta_i = 2 q (1 - nu^2) / (pi E) [ln(2 h_i / b_H) - nu / (2 (1 - nu))], with b_H the
  Hertz half-width of the slice's line contact and h_i the distance from the flank to the
  tooth centre line (where the FE displacement is read);
- at each pinion position: loads P >= 0 with zero gap where loaded (active set), total
  transverse load F_bt = T1 / r_b1; the common approach delta is the STE along the line of
  action (transverse plane).
Two stiffnesses: hub-to-hub (bore to bore, what a rigid-gear system model needs when the
gears sit on shafts at their bores) and teeth-only (each body's rotation at its root
circle removed).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..gears.geometry import GearGeometry, pair_geometry
from ..gears.profile import FlankModifications, flank_deviation
from .compliance import GearSection, Influence, half_angle, influence, section_of
from .face import coupling_matrix
from .hertz import contact_approach


@dataclass
class LTCAResult:
    """STE and stiffness over one mesh cycle (SI).

    angle: pinion rotation (rad) over one mesh period; ste: approach along the line of
    action in the transverse plane (m), hub-to-hub; ste_teeth: the same, bodies' twist
    removed; force: transverse load F_bt (N); loads: (n_pos, n_slices, n_cand) slice loads
    (N) and pair: their tooth-pair index; s: their position on the line of action (m).
    """

    angle: np.ndarray
    ste: np.ndarray
    ste_teeth: np.ndarray
    force: float
    torque: float
    base_radii: tuple[float, float]
    loads: np.ndarray
    pair: np.ndarray
    s: np.ndarray
    contact_ratio: float
    overlap_ratio: float
    slice_z: np.ndarray | None = None  # axial slice centres from mid-face (m)
    misalignment: float = 0.0  # transverse mismatch over the face imposed as a gap (m)
    face_width: float = math.nan  # b (m)
    face_coupling: bool = False  # slices coupled along the face (geardyn.contact.face)
    body_axial: bool = False  # bodies' out-of-plane compliance included
    body_spread: bool | str = False  # the blank spread along the face: True, "3d" or no

    def line_load(self) -> np.ndarray:
        """Load per unit face width (N/m) of every slice at every position, shape
        (positions, slices), summed over the contact lines crossing the slice: the load
        distribution over face and roll angle. Each row times the slice width b/slices
        sums to ``force`` (the transverse base-tangent load F_bt the LTCA transmits)."""
        w = self.face_width / self.loads.shape[1]
        return self.loads.sum(axis=2) / w

    def face_load(self) -> np.ndarray:
        """Load per unit face width of each slice (N/m, summed over the contact lines
        crossing it), averaged over the mesh cycle: the face load distribution."""
        w = self.face_width / self.loads.shape[1]
        return self.loads.sum(axis=2).mean(axis=0) / w

    @property
    def k_hbeta(self) -> float:
        """Face load factor: peak over mean of the cycle-averaged face load distribution
        (``face_load``); 1 for a uniform distribution, NaN without load."""
        if not self.force > 0:
            return math.nan
        q = self.face_load()
        return float(q.max() / q.mean())

    @property
    def k_mean(self) -> float:
        """Hub-to-hub mean stiffness F_bt / mean STE (N/m, transverse line of action);
        NaN without load."""
        return self.force / float(np.mean(self.ste)) if self.force > 0 else math.nan

    @property
    def k_mean_teeth(self) -> float:
        return self.force / float(np.mean(self.ste_teeth)) if self.force > 0 else math.nan

    def harmonics(self, teeth_only: bool = False, orders: int = 5) -> np.ndarray:
        """Amplitudes (m) of STE orders 1..orders over the mesh cycle (one-sided)."""
        return fourier_amplitudes(self.ste_teeth if teeth_only else self.ste, orders)

    @property
    def k_secant(self) -> np.ndarray:
        """Secant mesh stiffness F_bt / STE at every position (N/m, hub-to-hub)."""
        return self.force / self.ste

    @property
    def ste_angle(self) -> np.ndarray:
        """STE as pinion rotation (rad): STE / r_b1."""
        return self.ste / self.base_radii[0]

    def pair_loads(self) -> dict[int, np.ndarray]:
        """Load carried by each tooth pair (N) at every position."""
        out: dict[int, np.ndarray] = {}
        for k in np.unique(self.pair[self.pair > -10**6]):
            out[int(k)] = np.where(self.pair == k, self.loads, 0.0).sum(axis=(1, 2))
        return out


def _interp_rows(radii: np.ndarray, r: float) -> tuple[int, int, float]:
    r = min(max(r, radii[1]), radii[-1])
    i = int(np.clip(np.searchsorted(radii, r) - 1, 0, len(radii) - 2))
    t = (r - radii[i]) / (radii[i + 1] - radii[i])
    return i, i + 1, t


def _interp_rows_v(radii: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                               np.ndarray]:
    """``_interp_rows`` over an array of radii."""
    r = np.clip(r, radii[1], radii[-1])
    i = np.clip(np.searchsorted(radii, r) - 1, 0, len(radii) - 2)
    t = (r - radii[i]) / (radii[i + 1] - radii[i])
    return i, i + 1, t


def _h(inf: Influence, r: float) -> float:
    i0, i1, t = _interp_rows(inf.radii, r)
    return float((1 - t) * inf.h[i0] + t * inf.h[i1])


def ltca(g1: GearGeometry, g2: GearGeometry, bore1: float, bore2: float, torque: float,
         E: float = 207e9, nu: float = 0.292, positions: int = 24, slices: int = 15,
         mods: tuple[FlankModifications | None, FlankModifications | None] = (None, None),
         refine: int = 1, cache=True, misalignment: float = 0.0,
         face_coupling: bool = False, body_axial: bool = False,
         body_spread: bool | str = False) -> LTCAResult:
    """LTCA of pinion g1 driving wheel g2 with ``torque`` (N m) on the pinion; the tooth
    forms follow each gear's basic rack (``GearGeometry.rack``); ``mods``: the pinion's and
    the wheel's flank modifications (tip and root relief, crowning), whose deviations open
    the unloaded gaps; ``misalignment``: a linear mismatch across the face (m, along the
    line of action in the transverse plane, signed as ``geardyn.static.Misalignment``:
    positive closes the +z end), the unloaded gap -misalignment z / b about mid-face
    (ISO 6336-1 Annex E: F_beta_y as an initial gap); ``face_coupling``: couple the slices
    along the face through each gear's tooth-plate influence (``geardyn.contact.face``;
    False: uncoupled slices, the thin-slice model); ``body_axial``: add each gear body's
    axial (out-of-plane) compliance under the helical axial force, from a 3D FE model of
    the blank held at its bore (``geardyn.contact.body``; hub-to-hub STE only, nothing for
    a spur pair); ``body_spread``: True spreads the part of the plane compliance that is
    each body's rotation at its root circle along the face by the blank's torsion
    (``geardyn.contact.face.blank_coupling_matrix``); "3d" spreads the blank's whole share
    (the plane compliance less that of the same section with a rigid blank,
    ``GearSection.body_factor``) with the blank's 3D response along the face
    between teeth d apart (``geardyn.contact.body.face_spread_matrices``), the parts of a
    tooth's share on itself that come from its root couple with the couple's own, narrower,
    3D shape (``_blank_share_parts``, ``geardyn.contact.body.root_spread_matrices``);
    False: slice by slice (hub-to-hub only;
    a uniform load along the face is unchanged either way)."""
    secs = [section_of(g, bore, E, nu) for g, bore in ((g1, bore1), (g2, bore2))]
    infs = [influence(sec, refine, cache) for sec in secs]
    pg = pair_geometry(g1, g2)
    rb1, rb2 = g1.base_radius, g2.base_radius
    ra1, ra2 = secs[0].tip_radius, secs[1].tip_radius
    gT = pg.centre_distance * math.sin(pg.working_pressure_angle)  # T1T2
    sA = gT - math.sqrt(ra2**2 - rb2**2)
    sE = math.sqrt(ra1**2 - rb1**2)
    pbt = 2.0 * math.pi * rb1 / g1.teeth
    b = min(g1.face_width, g2.face_width)
    tb = math.tan(g1.base_helix_angle) if g1.helix_angle > 0 else 0.0
    w = b / slices
    zs = (np.arange(slices) + 0.5) * w - b / 2
    G = None
    if face_coupling and slices > 1:
        G = [coupling_matrix(slices, w, g.pitch_radius - sec.root_radius, nu)
             for sec, g in zip(secs, (g1, g2), strict=True)]
    ext = 0.35 * pbt
    F = torque / rb1
    angles = np.arange(positions) * (2.0 * math.pi / g1.teeth) / positions
    maxc = int(math.ceil((sE - sA + 2 * ext) / pbt)) + 1
    loads = np.zeros((positions, slices, maxc))
    pairs = np.full((positions, slices, maxc), -10**9, dtype=int)
    spos = np.full((positions, slices, maxc), np.nan)
    ste = np.zeros(positions)
    ste_t = np.zeros(positions)
    # teeth-only influence: remove each body's root-circle rotation (rigid twist) seen
    # along the line of action at the base radius
    Ct = [inf.C - sec.base_radius * inf.theta_root[None, None, :, :]
          for inf, sec in zip(infs, secs, strict=True)]
    # the body's part of the hub-to-hub compliance, spread along the face by the blank
    spread = None  # (teeth part, blank part, along-face shape) per gear
    if body_spread == "3d" and slices > 1:
        import dataclasses

        from .body import Blank, face_spread_matrices, root_spread_matrices

        rigid = [influence(dataclasses.replace(sec, body_factor=1e3), refine, cache).C
                 for sec in secs]
        # the blank share of a tooth on itself split into the rim's response to the
        # tooth's root force and to its root couple, each with its own 3D face shape
        # (0006, "The blank share's couple"); between teeth: the force's shape per distance
        parts = []
        for g, held, sec, inf, rig in ((g1, bore1, secs[0], infs[0], rigid[0]),
                                       (g2, bore2, secs[1], infs[1], rigid[1])):
            blank = Blank(g.teeth, held, sec.root_radius, b, E, nu)
            S = face_spread_matrices(blank, slices, refine, cache)
            Sr = root_spread_matrices(blank, slices, refine, cache)
            rest, cross, couple, _ = _blank_share_parts(sec, inf, inf.C - rig)
            parts.append(((rest, S), (cross, np.stack([Sr[1]] * len(S))),
                          (couple, np.stack([Sr[2]] * len(S)))))
        spread = (rigid, [tuple(p[k] for p in parts) for k in range(3)])
    elif body_spread and slices > 1:
        from .face import blank_coupling_matrix

        spread = (Ct, [tuple((inf.C - c, blank_coupling_matrix(slices, w, held,
                                                              sec.root_radius))
                             for inf, c, held, sec in zip(infs, Ct, (bore1, bore2), secs,
                                                          strict=True))])

    def gap(s: float, z: float) -> float:
        g = 0.0
        if s > sE:  # pinion tip corner beyond the end of the path
            L = (s * s - sE * sE) / (2.0 * rb1)
            g += 0.5 * L * L * (1.0 / s + 1.0 / (gT - s))
        elif s < sA:  # wheel tip corner before the start
            L = ((gT - s) ** 2 - (gT - sA) ** 2) / (2.0 * rb2)
            g += 0.5 * L * L * (1.0 / max(s, 1e-6) + 1.0 / (gT - s))
        # flank modifications of both gears at their contact radii (tip corners: the tip),
        # each at its own axial coordinate: the faces are centred on each other, so the
        # contact's mid-face z = 0 is the middle of each gear's own face (a wider gear's
        # crowning or end relief lies partly outside the contact)
        r1 = ra1 if s > sE else math.hypot(rb1, s)
        r2 = ra2 if s < sA else math.hypot(rb2, gT - s)
        for m, r in ((mods[0], r1), (mods[1], r2)):
            if m is not None:
                g += float(flank_deviation(r, z + m.face_width / 2, m))
        if misalignment:
            g -= misalignment * z / b
        return g

    axial: np.ndarray | None = None
    if body_axial and tb != 0.0:
        from .body import Blank, axial_compliance

        axial = tb * tb * np.sum([
            axial_compliance(Blank(g.teeth, bore, sec.root_radius, g.face_width, E, nu),
                             refine, cache)
            for g, bore, sec in ((g1, bore1, secs[0]), (g2, bore2, secs[1]))], axis=0)

    for p, th in enumerate(angles):
        s0 = sA + rb1 * th
        cands = []  # (slice, k, s, r1, r2, gap)
        for j, z in enumerate(zs):
            sj = s0 + z * tb
            k_lo = int(math.floor((sA - ext - sj) / pbt))
            k_hi = int(math.ceil((sE + ext - sj) / pbt))
            ks = [k for k in range(k_lo, k_hi + 1) if sA - ext <= sj + k * pbt <= sE + ext]
            if not ks:
                continue
            kmid = ks[len(ks) // 2]
            for k in ks:
                s = sj + k * pbt
                r1 = ra1 if s > sE else math.hypot(rb1, s)
                r2 = ra2 if s < sA else math.hypot(rb2, gT - s)
                cands.append((j, k, kmid, s, r1, r2, gap(s, z)))
        gaps = np.array([c[6] for c in cands])
        R1 = np.array([max(c[3], 1e-4) for c in cands])
        R2 = np.array([max(gT - c[3], 1e-4) for c in cands])
        h = (np.array([_h(infs[0], c[4]) for c in cands]),
             np.array([_h(infs[1], c[5]) for c in cands]))
        local = functools.partial(_local_compliance, w=w, R1=R1, R2=R2, h=h, E=E, nu=nu)
        for which, Cs in (("hub", [infs[0].C, infs[1].C]), ("teeth", Ct)):
            if which == "hub" and spread is not None:  # teeth as the slices say, body spread
                A = _compliance_matrix(cands, infs, spread[0], w, G)
                for part in spread[1]:  # (C, shape) of the pinion and of the wheel
                    A = A + _compliance_matrix(cands, infs, [q[0] for q in part], w,
                                               [q[1] for q in part])
            else:
                A = _compliance_matrix(cands, infs, Cs, w, G)
            if axial is not None and which == "hub":
                A = A + _axial_matrix(cands, axial)
            P, delta = _contact(A, gaps, F, local)
            if which == "hub":
                ste[p] = delta
                for i, c in enumerate(cands):
                    slot = np.argmax(pairs[p, c[0]] == -10**9)
                    loads[p, c[0], slot] = P[i]
                    pairs[p, c[0], slot] = int(math.floor((s0 - sA) / pbt)) + c[1]
                    spos[p, c[0], slot] = c[3]
            else:
                ste_t[p] = delta
    return LTCAResult(angles, ste, ste_t, F, torque, (rb1, rb2), loads, pairs, spos,
                      (sE - sA) / pbt, b * tb / pbt, zs, float(misalignment), b,
                      G is not None, axial is not None,
                      (body_spread if body_spread == "3d" else True) if spread is not None
                      else False)


def _blank_share_parts(sec: GearSection, inf: Influence, Cb: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The plane blank share Cb (C's shape) as (rest, cross, couple): a tooth's share on
    itself (same offset) fitted, by least squares over the flank rows, as the response of
    the rim under a rigid tooth to the tooth's root resultant, Cb[i, j] = v_i' B w_j with
    w_j = (F_t, M): the tangential force and the couple about the root circle's point on
    the tooth axis of a unit line-of-action load on the flank at radii[j], and
    v_i = (d_t, -(r_i - r_f) d_t): what the centre-line point at radii[i] reads along the
    line of action of a rim translation and tilt there (d_t: the line of action's
    tangential component). couple: the B_mm term, cross: B_tm and B_mt, on the same tooth
    only; rest: everything else (the force's term, the fit's residual, teeth apart);
    the fit's rms residual over the block's peak."""
    r = inf.radii
    psi = half_angle(sec, r)
    ar = np.arccos(np.clip(sec.base_radius / r, -1.0, 1.0))
    th = math.pi / 2 - psi  # flank point's angle (tooth axis +y, compliance.loa_dir)
    radial = np.stack([np.cos(th), np.sin(th)])
    tang = np.stack([np.sin(th), -np.cos(th)])
    d = -(np.cos(ar) * tang + np.sin(ar) * radial)  # the load's direction
    pf = r * radial
    W = np.stack([d[0], pf[0] * d[1] - (pf[1] - sec.root_radius) * d[0]], axis=1)
    V = np.stack([d[0], -(r - sec.root_radius) * d[0]], axis=1)
    o = inf.offsets.index(0)
    rows = slice(1, None)  # row 0 lies on the root circle
    A = np.einsum("ik,jl->ijkl", V[rows], W[rows]).reshape(-1, 4)
    y = Cb[o, rows, o, rows].reshape(-1)
    B = np.linalg.lstsq(A, y, rcond=None)[0]
    err = float(np.sqrt(np.mean((A @ B - y) ** 2)) / np.abs(y).max())
    B = B.reshape(2, 2)
    same = np.zeros(Cb.shape)
    for a in range(len(inf.offsets)):
        same[a, :, a, :] = 1.0
    couple = same * np.outer(V[:, 1] * B[1, 1], W[:, 1])[None, :, None, :]
    cross = same * (np.outer(V[:, 0] * B[0, 1], W[:, 1])
                    + np.outer(V[:, 1] * B[1, 0], W[:, 0]))[None, :, None, :]
    return Cb - couple - cross, cross, couple, err


def _compliance_matrix(cands: list[tuple], infs: list[Influence], Cs: list[np.ndarray],
                       w: float, G: list[np.ndarray] | None = None) -> np.ndarray:
    """Slice-load compliance (m/N) between the candidate contacts: pinion plus wheel
    influence coefficients at their radii and tooth offsets, over the slice width.

    G None: slices are not coupled (thin-slice model). Otherwise G[g][i, j] is gear g's
    share of slice j's load felt at slice i (``geardyn.contact.face``): the coefficient of
    contacts a (slice i) and b (slice j) is G[g][i, j] times the plane coefficient of
    their tooth offsets, both counted from slice i's middle tooth; where one of them falls
    outside the offsets the plane model holds (slice j's contact on a tooth two pitches
    from slice i's middle tooth), the plane coefficient at the same tooth distance (the
    plane gear is periodic; 0006, "Pairs of teeth the coupling dropped"); teeth further
    apart than the plane offsets span are not coupled. G[g] of shape (n_d, slices,
    slices): a shape per tooth distance d = |offset a - offset b| (the last for d >= n_d)."""
    n = len(cands)
    sl = np.array([c[0] for c in cands])
    k = np.array([c[1] for c in cands])
    kmid = np.array([c[2] for c in cands])
    same = sl[:, None] == sl[None, :]
    A = np.zeros((n, n))
    for g, (inf, C, sgn, col) in enumerate(((infs[0], Cs[0], -1, 4), (infs[1], Cs[1], +1, 5))):
        r = np.array([c[col] for c in cands])
        i0, i1, ti = _interp_rows_v(inf.radii, r)
        oa = sgn * (k - kmid)  # observed tooth, from its slice's middle tooth
        ob = sgn * (k[None, :] - kmid[:, None])  # loaded tooth, from the same one
        offs = np.array(inf.offsets)
        ia = np.searchsorted(offs, oa)
        ib = np.searchsorted(offs, ob)
        ok_a = (ia < len(offs)) & (offs[np.minimum(ia, len(offs) - 1)] == oa)
        ok_b = (ib < len(offs)) & (offs[np.minimum(ib, len(offs) - 1)] == ob)
        ok = ok_a[:, None] & ok_b
        ia_, ib_ = np.minimum(ia, len(offs) - 1)[:, None], np.minimum(ib, len(offs) - 1)
        if G is not None:
            # the plane gear is periodic (C depends on the tooth distance only, to
            # round-off), so a pair whose teeth fall outside the offsets counted from
            # slice a's middle tooth is read at offsets with the same distance
            dd = oa[:, None] - ob
            sa = np.where(np.abs(dd) <= 1, dd, np.sign(dd))
            sb = np.where(np.abs(dd) <= 1, 0, -np.sign(dd))
            ja, jb = np.searchsorted(offs, sa), np.searchsorted(offs, sb)
            fill = (~ok & (np.abs(dd) <= 2) & (offs[np.minimum(ja, len(offs) - 1)] == sa)
                    & (offs[np.minimum(jb, len(offs) - 1)] == sb))
            ia_ = np.where(fill, np.minimum(ja, len(offs) - 1), ia_)
            ib_ = np.where(fill, np.minimum(jb, len(offs) - 1), ib_)
            ok = ok | fill
        ok = ok & (same if G is None else True)
        I0, I1, TI = i0[:, None], i1[:, None], ti[:, None]
        J0, J1, TJ = i0[None, :], i1[None, :], ti[None, :]
        row0 = (1 - TI) * C[ia_, I0, ib_, J0] + TI * C[ia_, I1, ib_, J0]
        row1 = (1 - TI) * C[ia_, I0, ib_, J1] + TI * C[ia_, I1, ib_, J1]
        c = (1 - TJ) * row0 + TJ * row1
        if G is not None and G[g].ndim == 3:  # a shape per tooth distance
            dist = np.minimum(np.abs(oa[:, None] - ob), G[g].shape[0] - 1)
            c = G[g][dist, sl[:, None], sl[None, :]] * c
        elif G is not None:
            c = G[g][sl[:, None], sl[None, :]] * c
        A += np.where(ok, c, 0.0)
    A /= w
    return A


def _axial_matrix(cands: list[tuple], axial: np.ndarray) -> np.ndarray:
    """The bodies' axial compliance between contacts (m/N): tan(beta_b)^2 (c_1 + c_2) at
    the teeth's distance in pitches (``geardyn.contact.body``), uniform along the face;
    zero beyond the distances computed."""
    k = np.array([c[1] for c in cands])
    d = np.abs(k[:, None] - k[None, :])
    return np.where(d < len(axial), axial[np.minimum(d, len(axial) - 1)], 0.0)


def _local_compliance(P, *, w, R1, R2, h, E, nu) -> np.ndarray:
    """Secant local contact compliance (m/N) of each loaded slice contact: Weber's
    flattening (geardyn.contact.hertz.contact_approach) over the load."""
    Pp = np.maximum(P, 1e-30)
    d = contact_approach(Pp / w, R1, R2, E, nu, h1=h[0], h2=h[1])
    return np.where(P > 0, d / Pp, 0.0)


def _contact(A: np.ndarray, g: np.ndarray, F: float, local, iters: int = 60):
    """Loads P >= 0 and approach delta with (A + diag(c_loc)) P + g = delta where P > 0,
    >= delta elsewhere, sum P = F. Active-set iteration with a secant update of the local
    (non-linear) contact compliance."""
    n = len(g)
    if F <= 0.0:
        return np.zeros(n), float(g.min())
    active = g <= g.min() + 1e-12
    cl = np.zeros(n)
    P = np.zeros(n)
    delta = 0.0
    for _ in range(iters):
        for _ in range(n + 2):
            idx = np.flatnonzero(active)
            m = len(idx)
            M = np.zeros((m + 1, m + 1))
            M[:m, :m] = A[np.ix_(idx, idx)] + np.diag(cl[idx])
            M[:m, m] = -1.0
            M[m, :m] = 1.0
            rhs = np.concatenate([-g[idx], [F]])
            x = np.linalg.solve(M, rhs)
            P = np.zeros(n)
            P[idx] = x[:m]
            delta = x[m]
            if (P[idx] < 0).any():
                active[idx[np.argmin(P[idx])]] = False
                continue
            u = A @ P + cl * P + g - delta
            pen = (~active) & (u < -1e-15)
            if pen.any():
                active[np.argmin(np.where(pen, u, np.inf))] = True
                continue
            break
        new = local(P)
        if np.allclose(new, cl, rtol=1e-6, atol=1e-18):
            break
        cl = new
    return P, float(delta)


def tangent_stiffness(lo: LTCAResult, hi: LTCAResult) -> np.ndarray:
    """dF/dSTE at every position (N/m) from two LTCA runs at neighbouring loads."""
    return (hi.force - lo.force) / (hi.ste - lo.ste)


def fourier_amplitudes(x: np.ndarray, orders: int = 5) -> np.ndarray:
    """One-sided amplitudes of orders 1..orders of a signal sampled over one period (the
    Nyquist order N/2 of an even N counts once; orders above it are not resolved: NaN)."""
    n = len(x)
    X = np.fft.rfft(x) / n
    amp = np.full(orders, np.nan)
    top = min(orders, len(X) - 1)
    amp[:top] = 2.0 * np.abs(X[1:top + 1])
    if n % 2 == 0 and top >= n // 2:
        amp[n // 2 - 1] = np.abs(X[n // 2])
    return amp
