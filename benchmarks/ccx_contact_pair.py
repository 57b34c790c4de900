"""The thesis helical pair in 3D contact (CalculiX) against geardyn's LTCA at the same
mesh position: slices only, + face coupling, + body axial, + both (issue 12).

Model (independent of geardyn's compliance models; only the tooth outline is shared):

- both gears of the thesis helical pair (Draca 2006 Table 2.2: z 30/60, m_t 2 mm,
  alpha_t 20 deg, beta 15 deg, face 15 mm, bores 12.5 mm radius, E 207 GPa, nu 0.292),
  each a **full 360 deg blank** from the bore to the root circle carrying **three teeth**
  (the pair in mesh at the chosen position and one on either side; the other teeth are
  left out: they carry no load and add little to the ring's stiffness); the tooth outline
  is geardyn's generated transverse form (``geardyn.contact.compliance.half_angle``,
  trochoidal fillet + involute), swept along the face as a helix (each transverse layer
  rotated by z tan(beta) / r);
- 20-node hexahedra (C3D20R), a mapped mesh in (radius, angle) for the blank (pitch/4
  elements around the three teeth, growing 1.5x to at most 30 deg elsewhere; radial
  sizes growing 1.5x from the root circle to the bore) and in (height, width) for each
  tooth (``--across`` elements across, ``--rows`` from root to tip), ``--layers`` along
  the face; quadratic elements put the flank nodes on the involute;
- support: the wheel bore held (all DOF); the pinion bore a rigid body (``*RIGID BODY``)
  whose rotation about the gear axis is prescribed (theta, clockwise: the driving
  direction), its other rotations and translations held. Torque: the moment reaction of
  the rotation node; the wheel's bore reactions are checked against it (z2/z1);
- contact: surface to surface, penalty (linear pressure-overclosure, 1e8 N/mm^3, as in
  the 2D Hertz check of docs/peers.md), slave: pinion loaded flank + tip land, master:
  wheel loaded flank + tip land, one contact pair per tooth pair (its total force and
  moment: ``*CONTACT PRINT, CF``), no friction, small displacements;
- the hub-to-hub STE is r_b1 |theta| (the wheel is held, the flanks start in exact
  conjugate contact, zero backlash: the geometric TE of unmodified involutes is zero);
  geardyn's LTCA is run at the torque the 3D run transmits, at the same position (its
  position grid of 24 per mesh cycle, index ``--position``), with the same slice stagger.

``write_inp`` also imposes a linear mismatch along the face (``mismatch``: a rigid tilt of
the pinion's rigid body, ``tilt_vector``; spur pairs only), splits each pinion flank into
one contact pair per element layer (``strips``) and prints the displacement of one line
of pinion bore nodes (set PCHK, read back by ``parse``): used by
``benchmarks/ccx_contact_misaligned.py``.

Run: ``.venv/bin/python benchmarks/ccx_contact_pair.py [--layers N --rows N --across N]
[--theta-urad T] [--spur]`` (needs ``ccx``; mesh 1 = the defaults, 16364 nodes, 2-3 min;
mesh 2 = ``--layers 10 --rows 8 --across 6``, 40732 nodes, about 15 min, one core).

Measured (ccx 2.20; position 19 of 24; 3D / geardyn hub-to-hub STE in brackets; full
tables and the argument in docs/decisions/0006-face-coupling.md):

- spur control, mesh 1, 96.07 N m: 3D 17.478 um, geardyn 17.642 um (0.991);
- spur control, mesh 2, 95.88 N m: 3D 17.478 um, geardyn 17.611 um (0.992);
- helical, mesh 1, ``--theta-urad 850``, 116.94 N m: 3D 23.962 um; slices 20.470 (1.171),
  + face coupling 20.085 (1.193), + body axial 23.871 (1.004), + both 23.473 (1.021);
- helical, mesh 1, ``--theta-urad 727``, 99.82 N m: 3D 20.495 um; slices 17.609 (1.164),
  + face coupling 17.256 (1.188), + body axial 20.514 (0.999), + both 20.153 (1.017);
- helical, mesh 2, ``--theta-urad 727``, 98.05 N m: 3D 20.495 um; slices 17.313 (1.184),
  + face coupling 16.961 (1.208), + body axial 20.166 (1.016), + both 19.807 (1.035);
  tooth-pair loads 3D 846.5 / 2163.5 / 467.7 N, + both 865.9 / 2131.5 / 480.7 N, slices
  809.0 / 2245.0 / 424.1 N;
- helical, mesh 1, ``--position 21 --theta-urad 727``, 99.76 N m: 3D 20.495 um; slices
  17.603 (1.164), + face coupling 17.248 (1.188), + body axial 20.502 (1.000), + both
  20.141 (1.018); spur control there (``--spur``), 99.28 N m: 0.943.

The slice model alone is about 16 % too stiff against the 3D pair; the body's axial term
accounts for that within the 3D run's resolution (about +-3 %); the face coupling's
-1.8 % STE change at this position is not resolved (its sign is opposite to the 3D
excess), its shift of load toward the side tooth pairs is in the 3D direction.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import geardyn
from geardyn.contact.compliance import GearSection, half_angle, section_of
from geardyn.contact.ltca import ltca
from geardyn.gears.geometry import GearGeometry, pair_geometry

DECKS = Path(__file__).resolve().parents[1] / "examples" / "draca2006"
DECK = DECKS / "helical-pair.toml"
E_MPA, NU = 207000.0, 0.292
PENALTY = 1e8  # N/mm^3
TEETH = (-1, 0, 1)


def angular_grid(z: int, per_pitch: int, coarse_deg: float = 30.0) -> np.ndarray:
    """Element boundaries (rad, from tooth 0's centre), closed: pitch/per_pitch over teeth
    -1..1 (+-1.5 pitches), growing 1.5x up to ``coarse_deg`` around the rest."""
    p = 2 * math.pi / z
    h = p / per_pitch
    n_f = int(round(3 * per_pitch))
    fine = -1.5 * p + h * np.arange(n_f + 1)
    side = [1.5 * p]
    s = h
    cap = math.radians(coarse_deg)
    while True:
        s = min(1.5 * s, cap)
        if side[-1] + 1.5 * s > math.pi:
            break
        side.append(side[-1] + s)
    if math.pi - side[-1] > cap:  # split the last gap
        side.append(0.5 * (side[-1] + math.pi))
    plus = np.array(side[1:] + [math.pi])
    # symmetric: -pi .. -1.5p, fine, 1.5p .. pi (pi and -pi are the same boundary)
    return np.concatenate([-plus[::-1], fine, plus[:-1]])


def radial_grid(bore: float, rf: float, h0: float) -> np.ndarray:
    """Element boundaries from the bore to the root circle, sizes growing 1.5x from h0 at
    the root circle, scaled to fit."""
    L = rf - bore
    sizes: list[float] = []
    s = h0
    while sum(sizes) < L:
        sizes.append(s)
        s *= 1.5
    sizes_a = np.array(sizes) * L / sum(sizes)
    return np.concatenate([[bore], bore + np.cumsum(sizes_a[::-1])])


@dataclass
class Mesh2D:
    """Quadratic quadrilaterals (8 nodes, counter-clockwise) of one gear in its own frame
    (tooth 0 along +y, loaded flank on its +x side), mm."""

    xy: np.ndarray          # (n, 2)
    corner: np.ndarray      # (n,) bool: a corner node (exists on every layer)
    quads: np.ndarray       # (m, 8)
    flank: dict[int, list[int]]  # tooth -> quad indices whose edge 2-3 is the loaded flank
    tip: dict[int, list[int]]    # tooth -> quad indices whose edge 3-4 is the tip land
    bore: np.ndarray        # node ids on the bore


def gear_mesh(g: GearGeometry, sec: GearSection, bore_mm: float, across: int, rows: int
              ) -> Mesh2D:
    z = g.teeth
    p = 2 * math.pi / z
    rf, ra = sec.root_radius * 1e3, sec.tip_radius * 1e3
    th = angular_grid(z, across) + math.pi / 2
    rr = radial_grid(bore_mm, rf, rf * p / across)
    nt, nr = len(th), len(rr) - 1
    thc = np.append(th, th[0] + 2 * math.pi)
    tl = np.empty(2 * nt)
    tl[0::2] = th
    tl[1::2] = 0.5 * (thc[:-1] + thc[1:])
    rl = np.empty(2 * nr + 1)
    rl[0::2] = rr
    rl[1::2] = 0.5 * (rr[:-1] + rr[1:])
    pts: dict[tuple[int, int], int] = {}
    xy: list[tuple[float, float]] = []
    corner: list[bool] = []

    def node(x: float, y: float, is_corner: bool) -> int:
        key = (round(x * 1e7), round(y * 1e7))
        if key not in pts:
            pts[key] = len(xy)
            xy.append((x, y))
            corner.append(is_corner)
        return pts[key]

    quads: list[list[int]] = []

    def quad(P) -> list[int]:
        """P(i, j) -> (x, y) on a local lattice; element with corners (0,0),(2,0),(2,2),(0,2)."""
        lat = [(0, 0), (2, 0), (2, 2), (0, 2), (1, 0), (2, 1), (1, 2), (0, 1)]
        return [node(*P(i, j), k < 4) for k, (i, j) in enumerate(lat)]

    bore_ids = set()
    for a in range(nr):
        for b in range(nt):
            def P(i, j, a=a, b=b):
                r, t = rl[2 * a + i], (tl[(2 * b + j) % (2 * nt)] if 2 * b + j < 2 * nt
                                       else tl[(2 * b + j) % (2 * nt)] + 2 * math.pi)
                return r * math.cos(t), r * math.sin(t)
            q = quad(P)
            quads.append(q)
            if a == 0:
                bore_ids.update((q[0], q[3], q[7]))
    flank: dict[int, list[int]] = {}
    tip: dict[int, list[int]] = {}
    eta = np.linspace(0.0, 1.0, 2 * rows + 1)
    radii = rf + (ra - rf) * eta**1.3
    psi = half_angle(sec, radii * 1e-3)
    psi[0] = p / 2
    xi = np.linspace(-1.0, 1.0, 2 * across + 1)
    for k in TEETH:
        c = math.pi / 2 + k * p
        flank[k], tip[k] = [], []
        for b in range(rows):
            for a in range(across):
                def P(i, j, a=a, b=b, c=c):
                    r = radii[2 * b + j]
                    t = c - xi[2 * a + i] * psi[2 * b + j]
                    return r * math.cos(t), r * math.sin(t)
                quads.append(quad(P))
                if a == across - 1:
                    flank[k].append(len(quads) - 1)
                if b == rows - 1:
                    tip[k].append(len(quads) - 1)
    X = np.array(xy)
    Q = np.array(quads)
    c4 = X[Q[:, :4]]
    area = 0.5 * np.sum(c4[:, :, 0] * np.roll(c4[:, :, 1], -1, 1)
                        - np.roll(c4[:, :, 0], -1, 1) * c4[:, :, 1], axis=1)
    assert (area > 0).all(), "quadrilaterals must be counter-clockwise"
    return Mesh2D(X, np.array(corner), Q, flank, tip, np.array(sorted(bore_ids)))


@dataclass
class Setup:
    g1: GearGeometry
    g2: GearGeometry
    s1: GearSection
    s2: GearSection
    centre: float  # mm
    phi1: float    # pinion rotation at mid-face (rad, ccw, from tooth 0 along +y)
    phi2: float    # wheel rotation (rad, ccw, after the half turn that faces it down)
    k0: int        # geardyn pair index of pinion tooth 0
    s_mid: float   # contact of pinion tooth 0 at mid-face on the line of action (m)


def setup(position: int, positions: int, deck: Path = DECK) -> Setup:
    gb = geardyn.load(deck).gearbox
    g1, g2 = gb.gears["g1"].geometry, gb.gears["g2"].geometry
    s1, s2 = section_of(g1, 0.0125, 207e9, NU), section_of(g2, 0.0125, 207e9, NU)
    pg = pair_geometry(g1, g2)
    rb1, rb2 = g1.base_radius, g2.base_radius
    gT = pg.centre_distance * math.sin(pg.working_pressure_angle)
    sA = gT - math.sqrt(s2.tip_radius**2 - rb2**2)
    sE = math.sqrt(s1.tip_radius**2 - rb1**2)
    pbt = 2 * math.pi * rb1 / g1.teeth
    s0 = sA + rb1 * position * (2 * math.pi / g1.teeth) / positions  # as ltca()
    k0 = int(round((0.5 * (sA + sE) - s0) / pbt))
    sc = s0 + k0 * pbt
    sP = rb1 * math.tan(pg.working_pressure_angle)
    # flanks through the pitch point at psi(r_p); rotating the pinion clockwise by d moves
    # its contact d r_b1 along the line of action; the wheel follows conjugately
    phi1 = float(half_angle(s1, np.array([g1.pitch_radius]))[0]) + (sP - sc) / rb1
    phi2 = float(half_angle(s2, np.array([g2.pitch_radius]))[0]) - (
        g1.teeth / g2.teeth) * (phi1 - float(half_angle(s1, np.array([g1.pitch_radius]))[0]))
    return Setup(g1, g2, s1, s2, pg.centre_distance * 1e3, phi1, phi2, k0, sc)


def action_direction(st: Setup) -> np.ndarray:
    """Unit vector of the line of action in the transverse plane (global frame of the
    deck: pinion axis at the origin, wheel at +y), the direction of the pinion's push on
    the wheel (a clockwise pinion rotation moves its contact point this way)."""
    a = pair_geometry(st.g1, st.g2).working_pressure_angle
    return np.array([math.cos(a), math.sin(a), 0.0])


def tilt_vector(st: Setup, mismatch: float) -> np.ndarray:
    """Small rigid rotation (rad, about the pinion axis point at mid-face) that advances the
    pinion's flank along the line of action by ``mismatch`` z / b (mm, positive closes the
    +z end, as ``ltca(misalignment=)``): omega = (f / b) e_z x e, e the line of action's
    direction in the transverse plane (the pinion's push on the wheel). Its in-plane part
    moves transverse points only along z (omega x r_T || e_z), which is tangent to a spur
    flank: to first order the gap changes by -f z / b and nothing else. Spur pairs only
    (a helical flank's normal has an axial part, so the axial motion would add a gap
    linear in s)."""
    if mismatch and st.g1.helix_angle != 0.0:
        raise ValueError(f"mismatch: the rigid tilt is for spur pairs, got a helix angle "
                         f"of {math.degrees(st.g1.helix_angle):g} deg")
    e = action_direction(st)
    return (mismatch / (st.g1.face_width * 1e3)) * np.cross([0.0, 0.0, 1.0], e)


def write_inp(path: Path, st: Setup, layers: int, rows: int, across: int, theta: float,
              mismatch: float = 0.0, strips: bool = False, blank_factor: float = 1.0
              ) -> dict:
    """Write the CalculiX deck. ``theta``: the pinion's prescribed rotation about its axis
    (rad); ``mismatch``: a linear mismatch along the face (mm, ``tilt_vector``) imposed
    as a rigid tilt of the pinion with the same rigid body; ``strips``: one contact pair
    per element layer along the face (the pinion's slave faces of layer c: set SP{t+1}L{c})
    so that each strip's force and moment are printed; ``blank_factor``: a diagnostic,
    the blanks (every element from the bore to the root circle) given ``blank_factor``
    times Young's modulus, the teeth unchanged."""
    b = st.g1.face_width * 1e3
    tb = math.tan(st.g1.base_helix_angle)
    rb1, rb2 = st.g1.base_radius * 1e3, st.g2.base_radius * 1e3
    m1 = gear_mesh(st.g1, st.s1, 12.5, across, rows)
    m2 = gear_mesh(st.g2, st.s2, 12.5, across, rows)
    K = 2 * layers + 1
    zl = np.linspace(-b / 2, b / 2, K)
    info = {"elements": 0, "nodes": 0}
    with path.open("w") as f:
        f.write("*HEADING\ngeardyn helical pair in contact (benchmarks/ccx_contact_pair.py)\n")
        f.write("*NODE\n")
        base = {}
        off = 0
        for gname, m in (("P", m1), ("W", m2)):
            base[gname] = off
            for n, (x, y) in enumerate(m.xy):
                for k in range(K):
                    if not m.corner[n] and k % 2:
                        continue
                    z = zl[k]
                    if gname == "P":  # s(z) = s_mid + z tan(beta_b): clockwise with z
                        a = st.phi1 - z * tb / rb1
                        X, Y = x * math.cos(a) - y * math.sin(a), x * math.sin(a) + y * math.cos(a)
                    else:
                        a = math.pi + st.phi2 + z * tb / rb2
                        X = x * math.cos(a) - y * math.sin(a)
                        Y = x * math.sin(a) + y * math.cos(a) + st.centre
                    f.write(f"{off + n * K + k + 1}, {X:.12e}, {Y:.12e}, {z:.12e}\n")
                    info["nodes"] += 1
            off += len(m.xy) * K
        ref, rot = off + 1, off + 2
        f.write(f"{ref}, 0., 0., 0.\n{rot}, 0., 0., 0.\n")
        e = 0
        faces: dict[str, list[tuple[int, str]]] = {}
        blank_ids: dict[str, list[int]] = {}
        e_range: dict[str, tuple[int, int]] = {}
        for gname, m in (("P", m1), ("W", m2)):
            o = base[gname]
            f.write(f"*ELEMENT, TYPE=C3D20R, ELSET=E{gname}\n")
            first = e + 1
            n_blank = len(m.quads) - len(TEETH) * rows * across  # gear_mesh: blank first
            blank_ids[gname] = []
            for c in range(layers):
                k = 2 * c
                for qi, q in enumerate(m.quads):
                    def n_(i, kk, o=o):
                        return o + int(i) * K + kk + 1
                    conn = ([n_(q[i], k) for i in range(4)] + [n_(q[i], k + 2) for i in range(4)]
                            + [n_(q[i], k) for i in range(4, 8)]
                            + [n_(q[i], k + 2) for i in range(4, 8)]
                            + [n_(q[i], k + 1) for i in range(4)])
                    e += 1
                    if qi < n_blank:
                        blank_ids[gname].append(e)
                    ids = [str(e)] + [str(x) for x in conn]
                    f.write(", ".join(ids[:16]) + ",\n" + ", ".join(ids[16:]) + "\n")
            nq = len(m.quads)
            e_range[gname] = (first, e)
            for t in TEETH:
                lst = []
                for c in range(layers):
                    lay = [(first + c * nq + qi, "S4") for qi in m.flank[t]]
                    lay += [(first + c * nq + qi, "S5") for qi in m.tip[t]]
                    if strips and gname == "P":
                        faces[f"{gname}{t + 1}L{c}"] = lay
                    lst += lay
                if not (strips and gname == "P"):
                    faces[f"{gname}{t + 1}"] = lst
            bore = [o + int(n) * K + k + 1 for n in m.bore for k in range(K)
                    if m.corner[n] or k % 2 == 0]
            f.write(f"*NSET, NSET={gname}BORE\n")
            for a in range(0, len(bore), 12):
                f.write(", ".join(map(str, bore[a:a + 12])) + "\n")
            if gname == "P":  # one bore line along the face: the rigid motion, read back
                n0 = next(int(n) for n in m.bore if m.corner[n])
                chk = [o + n0 * K + k + 1 for k in range(K)]
                info["check"] = (chk, zl.copy(), m.xy[n0].copy())
                f.write("*NSET, NSET=PCHK\n")
                for a in range(0, len(chk), 12):
                    f.write(", ".join(map(str, chk[a:a + 12])) + "\n")
        info["elements"] = e
        for name, lst in faces.items():
            f.write(f"*SURFACE, NAME=S{name}, TYPE=ELEMENT\n")
            for el, fc in lst:
                f.write(f"{el}, {fc}\n")
        f.write(f"*NSET, NSET=ROTN\n{rot}\n*NSET, NSET=REFN\n{ref}\n")
        f.write(f"*MATERIAL, NAME=STEEL\n*ELASTIC\n{E_MPA:.6e}, {NU}\n")
        if blank_factor == 1.0:
            f.write("*SOLID SECTION, ELSET=EP, MATERIAL=STEEL\n"
                    "*SOLID SECTION, ELSET=EW, MATERIAL=STEEL\n")
        else:
            f.write(f"*MATERIAL, NAME=BLANK\n*ELASTIC\n{E_MPA * blank_factor:.6e}, {NU}\n")
            for gname in ("P", "W"):
                bl = set(blank_ids[gname])
                teeth = [i for i in range(e_range[gname][0], e_range[gname][1] + 1)
                         if i not in bl]
                for nm, ids_ in ((f"B{gname}", sorted(bl)), (f"T{gname}", teeth)):
                    f.write(f"*ELSET, ELSET={nm}\n")
                    for a in range(0, len(ids_), 12):
                        f.write(", ".join(map(str, ids_[a:a + 12])) + "\n")
                f.write(f"*SOLID SECTION, ELSET=B{gname}, MATERIAL=BLANK\n"
                        f"*SOLID SECTION, ELSET=T{gname}, MATERIAL=STEEL\n")
        f.write(f"*RIGID BODY, NSET=PBORE, REF NODE={ref}, ROT NODE={rot}\n")
        f.write(f"*BOUNDARY\nWBORE, 1, 3\n{ref}, 1, 3\n")
        if not mismatch:
            f.write(f"{rot}, 1, 2\n")
        f.write("*SURFACE INTERACTION, NAME=SI\n*SURFACE BEHAVIOR, "
                f"PRESSURE-OVERCLOSURE=LINEAR\n{PENALTY:.3e}, 1.e-3\n")
        slaves = [(f"SP{t + 1}" + (f"L{c}" if strips else ""), f"SW{1 - t}")
                  for t in TEETH for c in (range(layers) if strips else [0])]
        for sl, ms in slaves:
            f.write("*CONTACT PAIR, INTERACTION=SI, TYPE=SURFACE TO SURFACE\n"
                    f"{sl}, {ms}\n")
        f.write("*STEP, INC=300\n*STATIC, SOLVER=SPOOLES\n0.25, 1.0, 1e-5, 0.5\n")
        f.write(f"*BOUNDARY\n{rot}, 3, 3, {theta:.12e}\n")
        if mismatch:
            w = tilt_vector(st, mismatch)
            f.write(f"{rot}, 1, 1, {w[0]:.12e}\n{rot}, 2, 2, {w[1]:.12e}\n")
        f.write("*NODE PRINT, NSET=ROTN\nRF\n*NODE PRINT, NSET=WBORE, TOTALS=ONLY\nRF\n"
                "*NODE PRINT, NSET=PCHK\nU\n")
        for sl, ms in slaves:
            f.write(f"*CONTACT PRINT, SLAVE={sl}, MASTER={ms}\nCF\n")
        f.write("*END STEP\n")
    return info


def run_ccx(path: Path) -> float:
    ccx = shutil.which("ccx")
    if ccx is None:
        raise RuntimeError("ccx (CalculiX) is not on PATH")
    env = dict(os.environ, OMP_NUM_THREADS="1", CCX_NPROC_STIFFNESS="1",
               CCX_NPROC_EQUATION_SOLVER="1")
    t = time.perf_counter()
    with (path.parent / "ccx.log").open("w") as log:
        subprocess.run([ccx, path.stem], cwd=path.parent, check=True, env=env, stdout=log,
                       stderr=subprocess.STDOUT, timeout=3000)
    return time.perf_counter() - t


def parse(path: Path) -> dict:
    """Last increment's rotation-node reaction (moment), wheel-bore total force and each
    contact pair's total force and moment about the origin (the pinion axis at mid-face)."""
    text = path.read_text()
    num = r"[-+]?\d*\.?\d+(?:[Ee][-+]?\d+)?"
    out: dict = {}
    rot = re.findall(r"forces \(fx,fy,fz\) for set ROTN and time[^\n]*\n\s*\n\s*\d+\s+(" + num
                     + r")\s+(" + num + r")\s+(" + num + ")", text)
    out["rot_rf"] = [float(v) for v in rot[-1]]
    wb = re.findall(r"total force \(fx,fy,fz\) for set WBORE and time[^\n]*\n\s*\n\s*(" + num
                    + r")\s+(" + num + r")\s+(" + num + ")", text)
    out["wbore"] = [float(v) for v in wb[-1]]
    blocks = re.findall(r"displacements \(vx,vy,vz\) for set PCHK and time[^\n]*\n\s*\n"
                        r"((?:\s*\d+(?:\s+" + num + r"){3}\n)+)", text)
    if blocks:  # last increment: node -> (ux, uy, uz) (mm)
        out["check_u"] = {int(v[0]): np.array([float(x) for x in v[1:]])
                          for v in (ln.split() for ln in blocks[-1].strip().splitlines())}
    cf: dict[str, np.ndarray] = {}
    for m in re.finditer(r"statistics for slave set (\w+), master set \w+ and time[^\n]*\n"
                         r"\s*\n[^\n]*\n\s*\n((?:\s*" + num + "){6})", text):
        cf[m.group(1)] = np.array([float(v) for v in m.group(2).split()])
    out["cf"] = cf
    return out


def load_centre(st: Setup, t: int, fm: np.ndarray) -> tuple[float, float]:
    """(transverse load F_bt of pinion tooth t (N), z of its load centre on the contact
    line (m, from mid-face)) from the pair's total force F and moment M about the pinion
    axis (N, N mm): the resultant's line r x F = M crosses the tooth's contact line
    s = s_mid - t p_bt + z tan(beta_b) in the plane of action."""
    F, M = fm[:3], fm[3:]
    Ft = abs(M[2]) / (st.g1.base_radius * 1e3)  # torque about the pinion axis / r_b1
    if np.linalg.norm(F) == 0:
        return 0.0, math.nan
    d = F[:2] / np.linalg.norm(F[:2])
    P = np.array([0.0, st.g1.pitch_radius * 1e3])
    T1 = P - (P @ d) * d
    es = d * np.sign((P - T1) @ d)
    r0 = np.cross(F, M) / (F @ F)  # the resultant's line: r0 + u F
    tb = math.tan(st.g1.base_helix_angle)
    pbt = 2 * math.pi * st.g1.base_radius / st.g1.teeth * 1e3
    # s(u) = (r0_xy + u F_xy - T1) . es ; z(u) = r0_z + u F_z ;
    # s(u) = s_mid - t pbt + z(u) tb
    a0 = (r0[:2] - T1) @ es - (st.s_mid * 1e3 - t * pbt) - r0[2] * tb
    a1 = F[:2] @ es - F[2] * tb
    u = -a0 / a1
    return float(Ft), float((r0[2] + u * F[2]) * 1e-3)


def geardyn_runs(torque: float, positions: int, slices: int, deck: Path = DECK) -> dict:
    gb = geardyn.load(deck).gearbox
    g1, g2 = gb.gears["g1"].geometry, gb.gears["g2"].geometry
    res = {}
    for name, fc, ba in (("slices", False, False), ("+face coupling", True, False),
                         ("+body axial", False, True), ("+both", True, True)):
        r = ltca(g1, g2, 0.0125, 0.0125, torque, 207e9, NU, positions=positions,
                 slices=slices, face_coupling=fc, body_axial=ba)
        res[name] = r
    return res


def add_run_args(ap: argparse.ArgumentParser, position: int, theta_urad: float) -> None:
    """The 3D run's mesh (mesh 1 by default), mesh position and prescribed rotation
    options, shared with ``ccx_contact_misaligned.py``."""
    ap.add_argument("--layers", type=int, default=6, help="elements along the face")
    ap.add_argument("--rows", type=int, default=6, help="tooth elements root to tip")
    ap.add_argument("--across", type=int, default=4, help="tooth elements across a pitch")
    ap.add_argument("--position", type=int, default=position, help="of 24 per mesh cycle")
    ap.add_argument("--theta-urad", type=float, default=theta_urad,
                    help="prescribed pinion rotation (urad, clockwise)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_run_args(ap, position=19, theta_urad=700.0)
    ap.add_argument("--keep", type=Path)
    ap.add_argument("--slices", type=int, default=15)
    ap.add_argument("--spur", action="store_true",
                    help="the same pair with beta = 0 (spur-pair.toml): the 3D model's bias")
    a = ap.parse_args()
    positions = 24
    deck = DECKS / "spur-pair.toml" if a.spur else DECK
    st = setup(a.position, positions, deck)
    theta = -a.theta_urad * 1e-6
    with tempfile.TemporaryDirectory() as tmp:
        wd = a.keep if a.keep else Path(tmp)
        wd.mkdir(parents=True, exist_ok=True)
        inp = wd / "pair.inp"
        info = write_inp(inp, st, a.layers, a.rows, a.across, theta)
        print(f"mesh: {info['nodes']} nodes, {info['elements']} C3D20R; layers {a.layers}, "
              f"tooth rows {a.rows}, across {a.across}", flush=True)
        wall = run_ccx(inp)
        r = parse(inp.with_suffix(".dat"))
    T = abs(r["rot_rf"][2]) * 1e-3  # N m
    rb1 = st.g1.base_radius
    ste = rb1 * abs(theta)
    print(f"ccx wall {wall:.0f} s; pinion torque {T:.3f} N m (moment of the rotation node), "
          f"wheel bore reaction {r.get('wbore')}")
    print(f"position {a.position}/24, pinion tooth 0 = geardyn pair {st.k0}, "
          f"mid-face contact s = {st.s_mid * 1e3:.3f} mm")
    print(f"3D: hub-to-hub STE {ste * 1e6:.3f} um at {T:.2f} N m, "
          f"secant stiffness {T / rb1 / ste / 1e6:.1f} MN/m")
    print(f"wheel bore total force (N): {np.round(r['wbore'], 1).tolist()}")
    cc = {t: load_centre(st, t, r["cf"][f"SP{t + 1}"]) for t in TEETH}
    print(" pinion tooth (geardyn pair): 3D load F_bt (N), load centre z (mm)")
    for t in TEETH:
        print(f"  {t:+d} ({st.k0 - t:+d}): {cc[t][0]:9.1f}  {cc[t][1] * 1e3:7.3f}")
    res = geardyn_runs(T, positions, a.slices, deck)
    print(f"geardyn LTCA at {T:.2f} N m, position {a.position}, {a.slices} slices:")
    print(" model            STE (um)  3D/geardyn  pair: load (N), load centre z (mm)")
    for name, g in res.items():
        q = g.loads[a.position]
        parts = []
        for t in TEETH:
            k = st.k0 - t
            w = np.where(g.pair[a.position] == k, q, 0.0).sum(axis=1)
            zc = float(w @ g.slice_z / w.sum()) if w.sum() > 0 else math.nan
            parts.append(f"{k:+d}: {w.sum():7.1f} {zc * 1e3:6.2f}")
        print(f" {name:15s} {g.ste[a.position] * 1e6:8.3f}  {ste / g.ste[a.position]:9.3f}"
              f"   " + " | ".join(parts))


if __name__ == "__main__":
    main()
