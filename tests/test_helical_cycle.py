"""The thesis helical pair's STE over one mesh cycle against a 3D contact FE run
(CalculiX, recorded in tests/data/ccx_helical_cycle.json with the command that made it;
docs/decisions/0006-face-coupling.md, "The helical STE over a mesh cycle").

The 3D run prescribes the pinion's rotation (727 urad) at 12 of the 24 positions of a
mesh cycle and reads the torque it transmits (99.6-102.6 N m). Both sides are compared
at one torque, T0 = 100 N m: the 3D STE at a position as r_b1 theta T0 / T (its secant
stiffness there), the LTCA run at T0 (its secant stiffness moves by at most 0.12 % over
those 3 %). Harmonics: of the 12 positions (orders 1-3 of the mesh frequency resolved).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import geardyn
from geardyn.contact.ltca import ltca

ROOT = Path(__file__).resolve().parents[1]
DATA = json.loads((ROOT / "tests" / "data" / "ccx_helical_cycle.json").read_text())
# the same run on the finer mesh 2 at every fourth position (the mesh convergence check)
DATA2 = json.loads((ROOT / "tests" / "data" / "ccx_helical_cycle_mesh2.json").read_text())
DECK = ROOT / "examples" / "draca2006" / "helical-pair.toml"
T0 = 100.0
E, NU, BORE = 207e9, 0.292, 0.0125  # the 3D run's material and bores (ccx_contact_pair)


def _harmonics(x: np.ndarray) -> np.ndarray:
    """Amplitudes of orders 1-3 of samples evenly spread over one period."""
    return np.abs(np.fft.rfft(x))[1:4] * 2 / x.size


@pytest.fixture(scope="module")
def cycle():
    gb = geardyn.load(DECK).gearbox
    g1, g2 = gb.gears["g1"].geometry, gb.gears["g2"].geometry
    pos = np.array([r["position"] for r in DATA["runs"]])
    torque = np.array([r["torque_n_m"] for r in DATA["runs"]])
    ste_3d = g1.base_radius * DATA["theta_rad"] * T0 / torque
    models = {}
    for name, kw in (("slices", {}), ("coupled", dict(face_coupling=True, body_axial=True))):
        r = ltca(g1, g2, BORE, BORE, T0, E, NU, positions=DATA["positions_per_cycle"],
                 slices=15, **kw)
        models[name] = np.asarray(r.ste)[pos]
    return ste_3d, models


@pytest.fixture(scope="module")
def cycle_3d(cycle):
    """The 3D cycle and the LTCA with face coupling, body axial and ``body_spread = "3d"``
    (the blank's 3D face shapes: about 100 s of 3D FE for the two gears, cached on disk)."""
    gb = geardyn.load(DECK).gearbox
    g1, g2 = gb.gears["g1"].geometry, gb.gears["g2"].geometry
    pos = np.array([r["position"] for r in DATA["runs"]])
    r = ltca(g1, g2, BORE, BORE, T0, E, NU, positions=DATA["positions_per_cycle"], slices=15,
             face_coupling=True, body_axial=True, body_spread="3d")
    return cycle[0], np.asarray(r.ste)[pos], np.asarray(r.ste)


def test_3d_first_harmonic_is_about_half_the_slice_models(cycle):
    """The issue's reading of another 3D run (face-wise load spreading cuts the slice
    model's first STE harmonic to about half) holds for ours: measured 280 nm against
    the slices' 534 nm (0.52). The band 0.4-0.65 says "about half"; the slice model's
    STE is the thesis' and stays as it is."""
    ste_3d, m = cycle
    ratio = _harmonics(ste_3d)[0] / _harmonics(m["slices"])[0]
    assert 0.4 < ratio < 0.65


def test_face_coupling_with_body_axial_follows_the_3d_cycle(cycle):
    """Face coupling + the body's axial compliance against the 3D cycle: the mean STE to
    3 % (the 3D mesh 1 is 1.7 % stiffer than mesh 2 at one position, and C3D20R
    converges from the stiff side: measured 2.0 %), the first two harmonics to 25 %
    (measured +11 % and -3 %): over the 12 positions the 3D/LTCA ratio scatters by
    +-0.3 % of the mean STE (60 nm), a fifth of the first harmonic's 280 nm. The slices
    alone miss both (mean 18 % stiff, first harmonic 1.9x), so the test tells the
    models apart."""
    ste_3d, m = cycle
    h3, hc, hs = _harmonics(ste_3d), _harmonics(m["coupled"]), _harmonics(m["slices"])
    assert m["coupled"].mean() == pytest.approx(ste_3d.mean(), rel=0.03)
    assert hc[:2] == pytest.approx(h3[:2], rel=0.25)
    assert abs(m["slices"].mean() / ste_3d.mean() - 1) > 0.1 and hs[0] > 1.5 * h3[0]


@pytest.mark.slow
def test_blank_spread_3d_follows_the_3d_cycle(cycle_3d):
    """Face coupling + body axial + the blank's 3D spread along the face
    (``body_spread = "3d"``: a tooth's root force and root couple each spread with its own
    3D shape; 0006, "The blank share's couple"): the mean STE to 3 % and the first two
    harmonics to 25 %, the tolerances argued above (measured: -2.1 %, 1.09x, 0.92x). The
    same option spoiled the cycle before (h1 0.28x, h2 1.39x of the 3D): it dropped the
    coupling of tooth pairs two pitches apart and spread the couple's part like the force's.
    The misaligned spur pair that needs this option: tests/test_misaligned_ccx.py."""
    ste_3d, m, _ = cycle_3d
    h3, hd = _harmonics(ste_3d), _harmonics(m)
    assert m.mean() == pytest.approx(ste_3d.mean(), rel=0.03)
    assert hd[:2] == pytest.approx(h3[:2], rel=0.25)


@pytest.mark.slow
def test_3d_cycle_on_the_finer_mesh(cycle_3d):
    """The 3D cycle on mesh 2 (40732 nodes, 8520 C3D20R; tests/data/
    ccx_helical_cycle_mesh2.json) at 6 of the 24 positions (every fourth: orders 1 and 2
    resolved) against mesh 1 at the same positions, and the LTCA of the test above against
    both. What the finer mesh says (measured, 0006 "The 3D helical cycle on a finer mesh"):
    - the 3D mean STE grows 1.6 % (1.1-2.0 % per position; C3D20R converges from the stiff
      side), within the 3 % read into mesh 1;
    - its first harmonic grows 27 % (270 -> 345 nm), its second falls 6 %: the 3D first
      harmonic is known to about a quarter, the size of the 25 % tolerance above, no better;
    - the LTCA's harmonics stay within 25 % of mesh 2's (measured 0.87x, 1.01x) while the
      slices' first harmonic stays far above (1.52x);
    - the LTCA's mean is 3.5 % stiffer than mesh 2's: outside the 3 % argued against mesh 1.
      Recorded as a miss of 2-6 % (a compliance the LTCA lacks; candidates in 0006: the
      teeth's and rim's axial terms under the helical load), so that a change that closes
      it, or widens it, shows up."""
    _, _, full = cycle_3d
    pos = np.array([r["position"] for r in DATA2["runs"]])
    t1 = {r["position"]: r["torque_n_m"] for r in DATA["runs"]}
    theta, rb1 = DATA2["theta_rad"], geardyn.load(DECK).gearbox.gears["g1"].geometry.base_radius
    m1 = rb1 * theta * T0 / np.array([t1[p] for p in pos])
    m2 = rb1 * theta * T0 / np.array([r["torque_n_m"] for r in DATA2["runs"]])
    assert 0.0 < m2.mean() / m1.mean() - 1 < 0.03
    h1, h2, hm = _harmonics(m1), _harmonics(m2), _harmonics(full[pos])
    assert hm[:2] == pytest.approx(h2[:2], rel=0.25)
    assert 0.02 < 1 - full[pos].mean() / m2.mean() < 0.06
    assert abs(h2[0] / h1[0] - 1) < 0.4 and h2[0] > h1[0]
