"""Static solve speed: ``geardyn.static.solve_static`` (restraints, LU solve, reactions,
bearing and mesh outputs, misalignment, equilibrium check) against a bare
``scipy.sparse.linalg.spsolve`` of the same reduced system K_ff u = f in the same process,
on the thesis benchmark gearbox (126 DOFs) and the ten-shaft 50,040-DOF train
(examples/large/ten_shafts.py). Best of several repeats; the system is built once (its
build time is printed apart). Also: a misaligned LTCA of the thesis pair (24 positions,
15 slices, 10 um across the face) with the compliance cached, against the aligned one
(target: under 2 s), also with the face coupling, the bodies' axial compliance and the
blank's 3D spread; and the whole misalignment loop on the benchmark (both meshes'
stiffness and STE from the LTCA, ``ltca.misalignment = "system"``: deck load, LTCAs and
static solves until the mismatch settles; target: under 30 s), against the deck load with
aligned LTCAs.
Run: ``.venv/bin/python benchmarks/static.py [--json]``.
"""

from __future__ import annotations

import json
import sys
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples" / "large"))

from ten_shafts import ten_shaft_deck  # noqa: E402

from geardyn.deck import load_gearbox, parse_deck, to_gearbox  # noqa: E402
from geardyn.fe.system import build_system  # noqa: E402
from geardyn.static import solve_static  # noqa: E402


def _best(fn, repeat=5):
    """Best wall time (s) of ``repeat`` single calls (timeit's recommended minimum)."""
    return min(timeit.repeat(fn, number=1, repeat=repeat))


def _case(name, gb, repeat):
    import scipy.sparse.linalg as sla

    t_build = _best(lambda: build_system(gb), max(1, repeat // 2))
    system = build_system(gb)
    res = solve_static(gb, system)
    fixed = [system.dofmap.index(d) for d in res.reactions]
    free = np.setdiff1d(np.arange(system.n_dof), fixed)
    f = np.zeros(system.n_dof)
    for dof, v in res.applied.items():
        f[system.dofmap.index(dof)] += v
    kff = system.K.tocsc()[free][:, free].tocsc()
    t_bare = _best(lambda: sla.spsolve(kff, f[free]), repeat)
    t_geardyn = _best(lambda: solve_static(gb, system), repeat)
    u = sla.spsolve(kff, f[free])
    diff = float(np.abs(u - res.X[free]).max() / np.abs(u).max())
    return {"case": name, "n_dof": system.n_dof, "build_s": t_build, "bare_spsolve_s": t_bare,
            "solve_static_s": t_geardyn, "ratio": t_geardyn / t_bare, "max_rel_diff": diff,
            "residual_force_n": float(np.abs(res.residual_force).max())}


def main() -> None:
    rows = [
        _case("thesis benchmark", load_gearbox(ROOT / "examples" / "draca2006" /
                                               "benchmark-consistent.toml"), 20),
        _case("ten shafts", to_gearbox(parse_deck(ten_shaft_deck(833))), 3),
    ]
    for r in rows[:2]:
        print(f"{r['case']:>17}: {r['n_dof']:6d} DOFs  build {r['build_s'] * 1e3:8.1f} ms  "
              f"bare spsolve {r['bare_spsolve_s'] * 1e3:8.2f} ms  solve_static "
              f"{r['solve_static_s'] * 1e3:8.2f} ms  ratio {r['ratio']:5.2f}  "
              f"same u to {r['max_rel_diff']:.1e}  |residual| {r['residual_force_n']:.1e} N")
    import math

    from geardyn.contact.ltca import ltca
    from geardyn.gears.geometry import THESIS_RACK, GearGeometry, normal_from_transverse

    beta = math.radians(15.0)
    mn, an = normal_from_transverse(2e-3, math.radians(20.0), beta)
    g1 = GearGeometry(30, mn, an, beta, "left", 0.015, 0.0, THESIS_RACK)
    g2 = GearGeometry(60, mn, an, beta, "right", 0.015, 0.0, THESIS_RACK)
    ltca(g1, g2, 0.0125, 0.0125, 100.0)  # fills the compliance cache
    t_aligned = _best(lambda: ltca(g1, g2, 0.0125, 0.0125, 100.0), 3)
    t_mis = _best(lambda: ltca(g1, g2, 0.0125, 0.0125, 100.0, misalignment=10e-6), 3)
    k = ltca(g1, g2, 0.0125, 0.0125, 100.0, misalignment=10e-6).k_hbeta
    print(f"misaligned LTCA, thesis pair, 24 positions: {t_mis:.3f} s (aligned {t_aligned:.3f} "
          f"s), K_Hbeta {k:.3f} at 10 um")
    rows.append({"case": "misaligned ltca", "ltca_s": t_mis, "aligned_ltca_s": t_aligned,
                 "k_hbeta": k})
    ltca(g1, g2, 0.0125, 0.0125, 100.0, body_axial=True)  # fills the blank cache
    t_cpl = _best(lambda: ltca(g1, g2, 0.0125, 0.0125, 100.0, misalignment=10e-6,
                               face_coupling=True), 3)
    t_all = _best(lambda: ltca(g1, g2, 0.0125, 0.0125, 100.0, misalignment=10e-6,
                               face_coupling=True, body_axial=True), 3)
    # the blank's 3D face shapes (body_spread = "3d"): computed once per gear, then cached
    ltca(g1, g2, 0.0125, 0.0125, 100.0, face_coupling=True, body_spread="3d")
    t_3d = _best(lambda: ltca(g1, g2, 0.0125, 0.0125, 100.0, misalignment=10e-6,
                              face_coupling=True, body_axial=True, body_spread="3d"), 3)
    print(f"  with face coupling {t_cpl:.3f} s, with coupling and body axial compliance "
          f"{t_all:.3f} s, and with the blank's 3D spread {t_3d:.3f} s")
    rows.append({"case": "misaligned ltca, coupled", "ltca_s": t_cpl,
                 "with_body_s": t_all, "with_3d_spread_s": t_3d})
    from geardyn.static.loop import close_loop

    deck = ROOT / "examples" / "draca2006" / "benchmark-consistent.toml"
    sets = [f"meshes.{m}.{k}=ltca" for m in ("m12", "m34") for k in ("stiffness", "ste")]
    none = sets + ['meshes.*.ltca={misalignment = "none"}']
    load_gearbox(deck, sets)  # fills the compliance cache of both stages
    t_loop = _best(lambda: load_gearbox(deck, sets), 3)
    t_none = _best(lambda: load_gearbox(deck, none), 3)
    loop = close_loop(load_gearbox(deck, sets), ["m12", "m34"])
    mis = {n: h[-1] * 1e6 for n, h in loop.history.items()}
    print(f"misalignment loop, thesis benchmark: deck load {t_loop:.3f} s (aligned LTCAs "
          f"{t_none:.3f} s), {loop.iterations} static solves, mismatch "
          + ", ".join(f"{n} {v:.3f} um" for n, v in mis.items()))
    rows.append({"case": "misalignment loop", "load_s": t_loop, "aligned_load_s": t_none,
                 "iterations": loop.iterations, "mismatch_transverse_um": mis})
    if "--json" in sys.argv:
        print(json.dumps(rows))


if __name__ == "__main__":
    main()
