"""Diagnostics of the LTCA's ``body_spread = "3d"`` against the two 3D contact runs (issue 12;
docs/decisions/0006-face-coupling.md, "The blank share's couple, and tooth pairs the
coupling dropped"). No CalculiX: the 3D results are the recorded ones.

- ``table``: the helical cycle (tests/data/ccx_helical_cycle.json, 100 N m, 15 slices, as
  tests/test_helical_cycle.py: mean STE over the 3D's, h1 and h2 as multiples of the 3D's)
  and the misaligned spur pair's load centre (position 21, f = 15 um at 62.36 N m, 3D mesh 2
  2.651 mm; f = 30 um at 68.57 N m, 4.102 mm) for the LTCA variants;
- ``dropped``: per position, the loaded contact pairs of the coupled helical LTCA whose
  teeth lie outside the plane model's offsets counted from the observing slice's middle
  tooth (coupled since by the tooth distance; before: not coupled);
- ``split``: the plane blank share of a tooth on itself fitted on the rigid tooth's root
  resultant (``ltca._blank_share_parts``): fit residual, the couple's share over the flank,
  the 3D blank's uniform-load response against the plane fit (the normalisation check), and
  the face shapes' middle rows;
- ``interface``: where the plane model's tooth 0 loads its body annulus: the nodal forces the
  tooth column puts on the root circle's nodes under a unit line-of-action load on the flank
  (rigid body, so the teeth see the foundation the blank share is measured against), as
  equivalent uniform widths over the pitch: tangential force a = sqrt(12 sum f_t y^2 /
  sum f_t), couple (radial forces linear across the tooth) a = sqrt(sum f_r y^3 /
  (0.15 sum f_r y)), y the arc coordinate across the tooth.

Run: ``PYTHONPATH=src python benchmarks/blank_share_diagnostics.py
table|dropped|split|interface``
(``table`` computes the blanks' 3D face shapes once, about 50 s a gear, then cached).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import ccx_contact_misaligned as mis  # noqa: E402

import geardyn  # noqa: E402
import geardyn.contact.ltca as ltca_mod  # noqa: E402
from geardyn.contact import body  # noqa: E402
from geardyn.contact.compliance import influence, section_of  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DATA = json.loads((ROOT / "tests" / "data" / "ccx_helical_cycle.json").read_text())
DECK = ROOT / "examples" / "draca2006" / "helical-pair.toml"
T0, E, NU, BORE = 100.0, 207e9, 0.292, 0.0125
VARIANTS = {"slices": {}, "+ face coupling + body axial": dict(face_coupling=True,
                                                                body_axial=True),
            "+ body axial + 3d": dict(body_axial=True, body_spread="3d"),
            "+ both + 3d": dict(face_coupling=True, body_axial=True, body_spread="3d")}
SPUR = ((15e-6, 62.36, 2.651e-3), (30e-6, 68.57, 4.102e-3))  # f, torque, 3D centre (mesh 2)


def _helical_gears():
    gb = geardyn.load(DECK).gearbox
    return gb.gears["g1"].geometry, gb.gears["g2"].geometry


def _harmonics(x: np.ndarray) -> np.ndarray:
    return np.abs(np.fft.rfft(x))[1:4] * 2 / x.size


def table() -> None:
    g1, g2 = _helical_gears()
    pos = np.array([r["position"] for r in DATA["runs"]])
    torque = np.array([r["torque_n_m"] for r in DATA["runs"]])
    ste3 = g1.base_radius * DATA["theta_rad"] * T0 / torque
    h3 = _harmonics(ste3)
    print(f"3D cycle: mean {ste3.mean() * 1e6:.3f} um, h1 {h3[0] * 1e9:.1f} nm, "
          f"h2 {h3[1] * 1e9:.1f} nm")
    for name, kw in VARIANTS.items():
        r = ltca_mod.ltca(g1, g2, BORE, BORE, T0, E, NU, positions=24, slices=15, **kw)
        st = np.asarray(r.ste)[pos]
        h = _harmonics(st)
        line = (f"{name:30s} mean {st.mean() / ste3.mean():.3f}, h1 {h[0] / h3[0]:.2f}x, "
                f"h2 {h[1] / h3[1]:.2f}x")
        spur_kw = {k: v for k, v in kw.items() if k != "body_axial"}
        fc = spur_kw.pop("face_coupling", False)
        for f, T, c3 in SPUR:
            zc = mis.geardyn_side(T, 21, f, 15, 5, fc, **spur_kw)[0]["zc"]
            line += f"; spur f = {f * 1e6:.0f} um centre {zc * 1e3:.3f} mm ({zc / c3:.2f})"
        print(line, flush=True)


def dropped() -> None:
    """Counts, at every position, the loaded pairs (both loads > 0) of the coupled helical
    LTCA that the offsets counted from the observing slice's middle tooth do not hold."""
    g1, g2 = _helical_gears()
    inner, solve = ltca_mod._compliance_matrix, ltca_mod._contact
    last: list = []
    rows: list[str] = []

    def compliance(cands, infs, Cs, w, G=None):
        last[:] = [cands, infs[0].offsets]
        return inner(cands, infs, Cs, w, G)

    def contact(A, g, F, local, iters=60):
        P, delta = solve(A, g, F, local, iters)
        cands, offs = last
        k = np.array([c[1] for c in cands])
        kmid = np.array([c[2] for c in cands])
        held = np.isin(k - kmid, offs)[:, None] & np.isin(k[None, :] - kmid[:, None], offs)
        on = (P > 0)[:, None] & (P > 0)[None, :]
        dist = np.abs(k[:, None] - k[None, :])[on & ~held]
        rows.append(f"{on.sum()} loaded pairs, {(on & ~held).sum()} outside the offsets "
                    f"(tooth distances {sorted(set(dist.tolist()))})")
        return P, delta

    ltca_mod._compliance_matrix, ltca_mod._contact = compliance, contact
    try:
        ltca_mod.ltca(g1, g2, BORE, BORE, T0, E, NU, positions=24, slices=15,
                      face_coupling=True, body_axial=True, body_spread="3d")
    finally:
        ltca_mod._compliance_matrix, ltca_mod._contact = inner, solve
    for p, line in enumerate(rows[::2]):  # hub-to-hub solves (the teeth-only ones follow)
        print(f"position {p:2d}: {line}")


def split() -> None:
    for g in _helical_gears():
        sec = section_of(g, BORE, E, NU)
        full = influence(sec)
        rigid = influence(dataclasses.replace(sec, body_factor=1e3))
        Cb = full.C - rigid.C
        rest, cross, couple, err = ltca_mod._blank_share_parts(sec, full, Cb)
        o = full.offsets.index(0)
        share = np.diag(couple[o, :, o, :]) / np.diag(Cb[o, :, o, :])
        heights = ", ".join(f"{(r - sec.root_radius) * 1e3:.1f}" for r in full.radii[3::3])
        print(f"z = {g.teeth}: fit rms residual {err:.4f} of the peak; couple's share of the "
              f"blank share at {heights} mm above the root circle: "
              f"{', '.join(f'{s:.2f}' for s in share[3::3])}")
        bl = body.Blank(g.teeth, BORE, sec.root_radius, g.face_width, E, NU)
        n = 15
        tt, tm, mm = body.root_face_influence(bl, n, read_on=(0,))
        w = g.face_width / n
        print(f"  3D uniform-load response (middle strip, per m of face): force "
              f"{tt[0][n // 2].sum() * w:.3e} m^2/N, couple {mm[n // 2].sum() * w:.3e} "
              f"rad m/(N m)")
        S = body.root_spread_matrices(bl, n)
        m = n // 2
        for name, s in zip(("force", "force-couple", "couple"), S, strict=True):
            print(f"  {name:13s} shape, middle row over its own strip at +1, +2, +4 strips: "
                  f"{s[m, m + 1] / s[m, m]:.3f} {s[m, m + 2] / s[m, m]:.3f} "
                  f"{s[m, m + 4] / s[m, m]:.3f}")


def interface() -> None:
    import math

    import scipy.sparse.linalg as sla
    from skfem import Basis, ElementQuad2, ElementVector, MeshQuad, condense

    from geardyn.contact.compliance import build_mesh, half_angle
    from geardyn.contact.elasticity import isotropic_stiffness

    for g in _helical_gears():
        sec = dataclasses.replace(section_of(g, BORE, E, NU), body_factor=1e3)
        gm = build_mesh(sec, 1)
        mesh = MeshQuad(gm.points, gm.cells)
        elem = ElementVector(ElementQuad2())
        cells = np.arange(mesh.t.shape[1])
        Kt = isotropic_stiffness(Basis(mesh, elem, intorder=4,
                                       elements=cells[gm.body_cells:]), sec.E, sec.nu)
        Kb = isotropic_stiffness(Basis(mesh, elem, intorder=4,
                                       elements=cells[:gm.body_cells]), sec.E, sec.nu)
        basis = Basis(mesh, elem, intorder=4)
        fixed = basis.nodal_dofs[:, gm.bore].ravel()
        free = np.setdiff1d(np.arange(basis.N), fixed)
        lu = sla.splu(condense(Kt + sec.body_factor * Kb, D=fixed, expand=False).tocsc())
        pitch = 2 * math.pi / sec.teeth
        xy = basis.doflocs
        rd = np.hypot(xy[0], xy[1])
        # the root circle's DOFs (edge midpoints lie inside it by the chord's sagitta)
        on = np.flatnonzero((rd > sec.root_radius * (1 - 1e-3))
                            & (rd < sec.root_radius * (1 + 1e-9)))
        comp = np.zeros(basis.N, dtype=int)
        comp[np.asarray(basis.nodal_dofs[1])] = 1
        if basis.facet_dofs.size:
            comp[np.asarray(basis.facet_dofs[1])] = 1
        keys = [(round(float(xy[0, i]), 12), round(float(xy[1, i]), 12)) for i in on]
        where = sorted(set(keys))
        index = {k: n for n, k in enumerate(where)}
        pts = np.array(where)
        ang = np.angle(np.exp(1j * (np.arctan2(pts[:, 1], pts[:, 0]) - math.pi / 2)))
        y = -ang * sec.root_radius  # across tooth 0 (its axis is +y), + on the loaded side
        e_r = np.stack([-np.sin(ang), np.cos(ang)], axis=1)
        e_t = np.stack([-np.cos(ang), -np.sin(ang)], axis=1)
        near = np.abs(ang) < 1.5 * pitch
        out = []
        for j in (6, 9, 12):
            r = gm.radii[j]
            ar = math.acos(sec.base_radius / r)
            th = math.pi / 2 - float(half_angle(sec, np.array([r]))[0])
            radial = np.array([math.cos(th), math.sin(th)])
            tang = np.array([math.sin(th), -math.cos(th)])
            F = np.zeros(basis.N)
            F[basis.nodal_dofs[:, gm.flank[0][j]]] = -(math.cos(ar) * tang
                                                       + math.sin(ar) * radial)
            U = np.zeros(basis.N)
            U[free] = lu.solve(F[free])
            f = -(Kt @ U)  # what the tooth column puts on the root circle
            fv = np.zeros((len(where), 2))
            for i, k in zip(on, keys, strict=True):
                fv[index[k], comp[i]] += f[i]
            fr, ft = (fv * e_r).sum(axis=1)[near], (fv * e_t).sum(axis=1)[near]
            yy, p_len = y[near], pitch * sec.root_radius
            a_t = math.sqrt(12 * (ft * yy**2).sum() / ft.sum()) / p_len
            a_m = math.sqrt((fr * yy**3).sum() / (0.15 * (fr * yy).sum())) / p_len
            out.append(f"{(r - sec.root_radius) * 1e3:.1f} mm: force {a_t:.2f}, "
                       f"couple {a_m:.2f} (sum f_t {ft.sum():.3f})")
        print(f"z = {sec.teeth}: equivalent widths / pitch, load above the root circle at "
              + "; ".join(out))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=("table", "dropped", "split", "interface"))
    {"table": table, "dropped": dropped, "split": split,
     "interface": interface}[ap.parse_args().what]()


if __name__ == "__main__":
    main()
