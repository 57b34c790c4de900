"""A misaligned spur pair in 3D contact (CalculiX) against geardyn's LTCA: where the load
sits along the face under a linear mismatch, uncoupled slices vs ``face_coupling``
(issue 12; docs/decisions/0006-face-coupling.md, "Misaligned pair against 3D contact").

The 3D model is ``benchmarks/ccx_contact_pair.py``'s (both gears of the thesis pair as full
blanks with three teeth, C3D20R, wheel bore held, pinion bore a rigid body, frictionless
penalty contact), with beta = 0 (``examples/draca2006/spur-pair.toml``) and two
additions from that script:

- the mismatch: the pinion's rigid body is also given a small rigid tilt
  (``ccx_contact_pair.tilt_vector``) that advances its flank along the line of action by
  f z / b: the gap -f z / b that ``ltca(misalignment=f)`` imposes (ISO 6336-1 Annex E:
  F_beta_y as an initial gap), the flanks still touching at mid-face before loading;
- the strips: one contact pair per element layer along the face, so that each strip's
  total force and moment are printed (face-to-face contact integrates over the slave
  faces, so a strip's force is its share of the integral, no node is shared between
  strips). Per tooth pair the 3D run gives the transverse load F_bt (moment about the
  pinion axis / r_b1), its load centre along the face (where the resultant crosses the
  contact line: the first moment of the contact force over the face) and the strip loads.

geardyn's LTCA runs at the torque the 3D run transmits, the same position and mismatch,
uncoupled and with ``face_coupling``, its slice loads summed over the same strips.

Position: 21 of 24 (pinion tooth 0 at s = 10.16 mm, inside the single-contact zone 9.24 to
10.89 mm of this pair): one tooth pair carries the whole load, so its distribution along
the face is not mixed with load sharing; the neighbours' tip corners stay clear below
about 20 um of mismatch at 60 N m.

Run: ``.venv/bin/python benchmarks/ccx_contact_misaligned.py [--mismatch-um 0 15 30]
[--layers N --rows N --across N] [--theta-urad T]`` (needs ``ccx``; mesh 1 = the defaults,
16364 nodes, about 2-3 min a case on one core; mesh 2 = ``--layers 10 --rows 8
--across 6``, 40732 nodes, about 10-15 min a case). Measured (ccx 2.20; full tables in
docs/decisions/0006-face-coupling.md, "Misaligned pair against 3D contact"):

- f = 15 um, mesh 2, 62.36 N m: load centre along the face 3D 2.651 mm; slices 1.393,
  + face coupling 1.570, diagnostic body lumped 1.869, + coupling 2.085 mm; K_strip
  (10 strips) 2.010 / 1.504 / 1.624; mesh 1: 3D 2.741 mm, mesh 0 (the test's) 2.833 mm;
- f = 30 um (partial contact), mesh 2, 68.57 N m: 3D 4.102 mm, slices 2.530, coupled
  2.805 mm;
- aligned, mesh 2: 3D / geardyn STE 0.958, the 3D's strips within 1 % of uniform;
- ``--blank-factor 100`` (mesh 1, the 3D blanks 100x stiffer, the teeth steel): 6879 N
  aligned at 13.25 um (2265 N with steel blanks), load centre 1.528 mm at 15 um: the
  tilt-equivalent compliance f b / (12 z_c) is then 0.93 of the uniform one (0.52 with
  steel blanks): the steep 3D distribution is the blanks'.

The 3D pair's load runs to the loaded end about 1.7x as far as the face-coupled LTCA's:
geardyn's edge load under misalignment is too low (open, issue 12).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import ccx_contact_pair as pair  # noqa: E402

import geardyn  # noqa: E402
import geardyn.contact.ltca as ltca_mod  # noqa: E402
from geardyn.contact.ltca import ltca  # noqa: E402
from geardyn.gears.geometry import GearGeometry  # noqa: E402

SPUR = pair.DECKS / "spur-pair.toml"


def run_3d(wd: Path, position: int, theta: float, mismatch: float, layers: int, rows: int,
           across: int, blank_factor: float = 1.0) -> dict:
    """One 3D contact run (``theta``: pinion rotation, rad, clockwise negative;
    ``mismatch``: f in mm). Returns torque (N m), STE (m), wall (s), nodes, and per pinion
    tooth t: F_bt (N), load centre z (m), strip F_bt (N, ``layers`` strips from -b/2).
    ``blank_factor``: the diagnostic of ``ccx_contact_pair.write_inp`` (stiffer blanks)."""
    st = pair.setup(position, 24, SPUR)
    inp = wd / "pair.inp"
    info = pair.write_inp(inp, st, layers, rows, across, theta, mismatch=mismatch, strips=True,
                          blank_factor=blank_factor)
    wall = pair.run_ccx(inp)
    r = pair.parse(inp.with_suffix(".dat"))
    rb1 = st.g1.base_radius * 1e3
    out: dict = {"torque": abs(r["rot_rf"][2]) * 1e-3, "ste": st.g1.base_radius * abs(theta),
                 "wall": wall, "nodes": info["nodes"], "elements": info["elements"],
                 "wbore": r["wbore"], "rot_rf": np.array(r["rot_rf"]), "setup": st}
    ids, zl, _ = info["check"]  # the rigid body's motion along the face, read back
    out["mismatch_read"] = math.nan
    if "check_u" in r:
        ue = np.array([r["check_u"][i] @ pair.action_direction(st) for i in ids])
        out["mismatch_read"] = float(np.polyfit(zl, ue, 1)[0] * st.g1.face_width * 1e3)
    for t in pair.TEETH:
        fm = [r["cf"][f"SP{t + 1}L{c}"] for c in range(layers)]
        total = np.sum(fm, axis=0)
        F, zc = pair.load_centre(st, t, total)
        out[t] = {"F": F, "zc": zc, "strips": np.array([abs(x[5]) / rb1 for x in fm]),
                  "moment": total[3:]}
    return out


@contextlib.contextmanager
def body_lumped(g1: GearGeometry, g2: GearGeometry) -> Iterator[None]:
    """Diagnostic only (not a geardyn model): while active, the LTCA's hub-to-hub slice
    compliance is split into the teeth part (each body's rigid rotation at its root circle
    removed, as geardyn's teeth-only STE does) and the body part (that rotation), and the
    body part is spread uniformly over the face (coupling matrix ones / n, rows summing to
    one: aligned loads unchanged) instead of slice by slice: the blank taken as rigid
    against twist varying along the face. At a single-contact position this leaves the
    load distribution to the teeth alone. It wraps geardyn.contact.ltca's private
    compliance assembly, hence the context manager."""
    orig = ltca_mod._compliance_matrix
    radii = (g1.base_radius, g2.base_radius)

    def lumped(cands, infs, Cs, w, G=None):
        if Cs[0] is not infs[0].C:  # the teeth-only pass: unchanged
            return orig(cands, infs, Cs, w, G)
        teeth = [inf.C - rb * inf.theta_root[None, None, :, :]
                 for inf, rb in zip(infs, radii, strict=True)]
        body = [inf.C - t for inf, t in zip(infs, teeth, strict=True)]
        n = max(c[0] for c in cands) + 1
        ones = np.full((n, n), 1.0 / n)
        return orig(cands, infs, teeth, w, G) + orig(cands, infs, body, w, [ones, ones])

    ltca_mod._compliance_matrix = lumped
    try:
        yield
    finally:
        ltca_mod._compliance_matrix = orig


@contextlib.contextmanager
def whole_blank_spread() -> Iterator[None]:
    """Diagnostic only (not a geardyn model): while active, the LTCA's hub-to-hub slice
    compliance is split into the rigid-blank part (the plane model solved with the body
    annulus 1000x stiffer, ``GearSection.body_factor``) and the whole blank's share (the
    rest: its rotation and its deformation under the tooth), and that share is spread
    along the face with the blank's torsion length lambda_b
    (``geardyn.contact.face.blank_coupling_matrix``). It over-spreads the deformation under
    the tooth; geardyn's ``body_spread = "3d"`` spreads the same share with the blank's own
    3D response instead (the rows ``body_spread 3d``)."""
    import dataclasses

    from geardyn.contact.compliance import influence
    from geardyn.contact.face import blank_coupling_matrix

    orig = ltca_mod._compliance_matrix

    def spread(cands, infs, Cs, w, G=None):
        if Cs[0] is not infs[0].C:  # the teeth-only pass: unchanged
            return orig(cands, infs, Cs, w, G)
        rigid = [influence(dataclasses.replace(inf.section, body_factor=1e3)).C
                 for inf in infs]
        blank = [inf.C - r for inf, r in zip(infs, rigid, strict=True)]
        n = max(c[0] for c in cands) + 1
        gb = [blank_coupling_matrix(n, w, inf.section.bore_radius, inf.section.root_radius)
              for inf in infs]
        return orig(cands, infs, rigid, w, G) + orig(cands, infs, blank, w, gb)

    ltca_mod._compliance_matrix = spread
    try:
        yield
    finally:
        ltca_mod._compliance_matrix = orig


def geardyn_side(torque: float, position: int, mismatch: float, slices: int, strips: int,
                 face_coupling: bool, lump: bool = False,
                 body_spread: bool | str = False) -> dict:
    """geardyn's LTCA at the same position and torque with ``misalignment = mismatch``
    (m); per tooth pair (keyed by the pinion tooth t of the 3D model): F_bt, load centre,
    strip loads (slices summed over ``strips`` equal strips; ``slices`` must be a
    multiple); STE. ``lump``: the ``body_lumped`` diagnostic; ``body_spread``: geardyn's
    ``ltca(body_spread=...)`` (True: the blanks' rotation by their torsion; "3d": the
    blanks' whole share by their 3D response along the face)."""
    if slices % strips:
        raise ValueError(f"slices: expected a multiple of the {strips} strips, got {slices}")
    gb = geardyn.load(SPUR).gearbox
    g1, g2 = gb.gears["g1"].geometry, gb.gears["g2"].geometry
    st = pair.setup(position, 24, SPUR)
    with body_lumped(g1, g2) if lump else contextlib.nullcontext():
        r = ltca(g1, g2, 0.0125, 0.0125, torque, pair.E_MPA * 1e6, pair.NU, positions=24,
                 slices=slices, misalignment=mismatch, face_coupling=face_coupling,
                 cache=True, body_spread=body_spread)
    q = r.loads[position]
    out: dict = {"ste": float(r.ste[position])}
    for t in pair.TEETH:
        w = np.where(r.pair[position] == st.k0 - t, q, 0.0).sum(axis=1)
        zc = float(w @ r.slice_z / w.sum()) if w.sum() > 0 else math.nan
        out[t] = {"F": float(w.sum()), "zc": zc,
                  "strips": w.reshape(strips, slices // strips).sum(axis=1)}
    return out


def k_strip(strips: np.ndarray) -> float:
    """Peak strip load over the mean strip load (the face load factor at strip
    resolution)."""
    return float(strips.max() / strips.mean()) if strips.sum() > 0 else math.nan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mismatch-um", type=float, nargs="+", default=[0.0, 15.0, 30.0],
                    help="transverse mismatch over the face (um; positive loads +z)")
    pair.add_run_args(ap, position=21, theta_urad=470.0)
    ap.add_argument("--slices", type=int, nargs="+", default=[30, 60],
                    help="geardyn slice counts (multiples of --layers)")
    ap.add_argument("--keep", type=Path, help="keep the ccx files here")
    ap.add_argument("--blank-factor", type=float, default=1.0,
                    help="diagnostic: the 3D blanks' Young's modulus times this (the "
                         "geardyn rows then do not model the same pair)")
    a = ap.parse_args()
    theta = -a.theta_urad * 1e-6
    for f_um in a.mismatch_um:
        with tempfile.TemporaryDirectory() as tmp:
            wd = (a.keep / f"f{f_um:g}") if a.keep else Path(tmp)
            wd.mkdir(parents=True, exist_ok=True)
            d = run_3d(wd, a.position, theta, f_um * 1e-3, a.layers, a.rows, a.across,
                       a.blank_factor)
        st = d["setup"]
        T = d["torque"]
        print(f"\n== mismatch {f_um:g} um, position {a.position}/24 (s = {st.s_mid * 1e3:.2f} "
              f"mm), mesh: {d['nodes']} nodes, {d['elements']} C3D20R, layers {a.layers}, "
              f"rows {a.rows}, across {a.across}; ccx wall {d['wall']:.0f} s", flush=True)
        print(f"3D: torque {T:.3f} N m, STE {d['ste'] * 1e6:.3f} um, wheel bore force "
              f"{np.round(d['wbore'], 1).tolist()} N, mismatch read on the pinion bore "
              f"{d['mismatch_read'] * 1e3:.3f} um")
        rows = [("3D", d)]
        for n in a.slices:
            for fc in (False, True):
                rows.append((f"geardyn {n} sl{' +fc' if fc else ''}",
                             geardyn_side(T, a.position, f_um * 1e-6, n, a.layers, fc)))
        for fc in (False, True):  # diagnostic, not a model: the body spread over the face
            rows.append((f"diag. body lumped{' +fc' if fc else ''}",
                         geardyn_side(T, a.position, f_um * 1e-6, a.slices[0], a.layers, fc,
                                      lump=True)))
        for fc in (False, True):  # geardyn's body_spread, and the whole-blank bracket
            for spread in (True, "3d"):
                rows.append((f"body_spread {spread}{' +fc' if fc else ''}",
                             geardyn_side(T, a.position, f_um * 1e-6, a.slices[0], a.layers,
                                          fc, body_spread=spread)))
            with whole_blank_spread():
                rows.append((f"diag. blank torsion{' +fc' if fc else ''}",
                             geardyn_side(T, a.position, f_um * 1e-6, a.slices[0], a.layers,
                                          fc)))
        print(" model              STE (um)  pair t: F_bt (N), centre z (mm) | pair 0: "
              "K_strip, strip loads (N) from -b/2")
        for name, g in rows:
            parts = " | ".join(f"{t:+d}: {g[t]['F']:7.1f} {g[t]['zc'] * 1e3:6.3f}"
                               for t in pair.TEETH)
            s0 = g[0]["strips"]
            print(f" {name:18s} {g['ste'] * 1e6:7.3f}  {parts} | {k_strip(s0):.3f} "
                  + " ".join(f"{x:6.1f}" for x in s0), flush=True)


if __name__ == "__main__":
    main()
