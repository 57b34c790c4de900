"""A misaligned spur pair: where geardyn's LTCA puts the load along the face against an
independent 3D contact FE run (CalculiX; benchmarks/ccx_contact_misaligned.py, built on
benchmarks/ccx_contact_pair.py: both gears of the thesis pair with beta = 0 as full
blanks with three teeth, C3D20R, wheel bore held, pinion bore a rigid body given its
rotation and a rigid tilt that opens the gap -f z / b, frictionless penalty contact).

A coarse version of the benchmark's mesh 1 (MESH: 9951 nodes, 1875 C3D20R, ccx 46 s on
one core); position 21 of 24 (single tooth pair in contact), f = 15 um, about 63 N m.
Strip loads are not used here: on this coarse mesh the aligned 3D run's five strips
scatter by +-29 % about uniform (the penalty pressure of coarse quadratic faces
oscillates along the face), 1 % on the benchmark's mesh 2. The quantity checked is the
load centre along the face (first moment of the contact force over the force), which a
coarse contact mesh resolves (docs/decisions/0006-face-coupling.md, "Misaligned pair
against 3D contact": 2.833 mm here, 2.741 mm on mesh 1, 2.651 mm on mesh 2; the 3D's
aligned control at the same position centred to 0.001 mm on every mesh).

What the 3D says, and what this file pins down:
- the 3D load runs much further to the loaded end than the LTCA's: load centre 2.65 mm
  (mesh 2) against 1.39 mm (slices) and 1.57 mm (face coupling): the plain coupling
  misses the 20 % tolerance (``test_plain_face_coupling_falls_short_of_3d``), the
  coupling with the blank's 3D spread along the face (``body_spread = "3d"``) meets it;
- face coupling moves the centre the 3D's way (it does: 1.39 -> 1.57 mm);
- the benchmark's own set-up: the rigid tilt read back on the pinion bore is the imposed
  mismatch, and the contact forces balance the rigid body's moment reactions.

Runs only where ``ccx`` is on PATH (.ci/run installs Debian's calculix-ccx).
"""

from __future__ import annotations

import importlib.util
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(shutil.which("ccx") is None,
                                 reason="CalculiX (ccx) not on PATH: 3D misaligned-pair "
                                        "check skipped (apt-get install calculix-ccx)")]

_PATH = Path(__file__).resolve().parents[1] / "benchmarks" / "ccx_contact_misaligned.py"
MESH = {"layers": 5, "rows": 4, "across": 3}  # benchmark mesh 1: 6, 6, 4
F_UM, THETA, POSITION, SLICES = 15.0, -470e-6, 21, 30


def _bench():
    spec = importlib.util.spec_from_file_location("ccx_contact_misaligned", _PATH)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def bench():
    return _bench()


@pytest.fixture(scope="module")
def run(bench, tmp_path_factory):
    d = bench.run_3d(tmp_path_factory.mktemp("ccx_mis"), POSITION, THETA, F_UM * 1e-3,
                     MESH["layers"], MESH["rows"], MESH["across"])
    g = {fc: bench.geardyn_side(d["torque"], POSITION, F_UM * 1e-6, SLICES, MESH["layers"],
                                fc) for fc in (False, True)}
    g["spread"] = bench.geardyn_side(d["torque"], POSITION, F_UM * 1e-6, SLICES,
                                     MESH["layers"], True, body_spread=True)
    # the blank's 3D spread at 15 slices (its 3D FE costs ~13 s per gear at 15 strips)
    g["3d"] = bench.geardyn_side(d["torque"], POSITION, F_UM * 1e-6, 15, MESH["layers"],
                                 True, body_spread="3d")
    return d, g


def test_tilt_and_equilibrium_of_the_3d_run(bench, run):
    """The 3D set-up: the mismatch read back on the pinion bore's nodes (their
    displacement along the line of action against z, fitted) is the imposed 15 um
    (tolerance 1e-4: the .dat's six digits; a rigid line fits exactly, and the rotation's
    second-order terms have no part along the line of action that grows with z, since the
    tilt axis is normal to it), the moment of the contact forces about the pinion axis
    point balances the rigid body's moment reaction (nothing else loads the pinion;
    0.5 %: the contact print's rounding and the penalty contact's residual), and one tooth
    pair carries the load (the position's single-contact zone)."""
    d, _ = run
    assert d["mismatch_read"] == pytest.approx(F_UM * 1e-3, rel=1e-4)
    m = np.sum([d[t]["moment"] for t in bench.pair.TEETH], axis=0)
    assert np.allclose(m, -d["rot_rf"], rtol=5e-3, atol=5e-3 * np.abs(d["rot_rf"]).max())
    assert d[0]["F"] > 0.99 * sum(d[t]["F"] for t in bench.pair.TEETH)


def test_face_coupling_moves_the_load_centre_towards_the_3d(run):
    """Load centre along the face: uncoupled slices < face coupling < 3D (this mesh:
    1.382, 1.558, 2.833 mm; benchmark mesh 2: 1.393, 1.570, 2.651 mm). The reference is
    the 3D run; the ordering is what the coupling claims (a plate carries the loaded
    end's deflection to its neighbours, so more load goes there) and what the 3D shows,
    by far more than the coupling gives (the miss below)."""
    d, g = run
    assert 0 < g[False][0]["zc"] < g[True][0]["zc"] < d[0]["zc"]


def test_body_spread_moves_the_load_centre_further_towards_the_3d(run):
    """With the bodies' rotation spread along the face by the blank's torsion
    (``body_spread``) as well as the face coupling, the centre moves on towards the 3D
    run's (benchmark mesh 2: 1.57 -> 2.06 mm against 2.65 mm), still short of it: the
    rest of the blank's deformation below the root circle is inside the plane model's
    teeth compliance, slice by slice (0006)."""
    d, g = run
    assert g[True][0]["zc"] < g["spread"][0]["zc"] < d[0]["zc"]


def test_plain_face_coupling_falls_short_of_3d(run):
    """The tolerance the LTCA must meet under a linear mismatch: its load centre within
    20 % of the 3D run's. Tolerance: this coarse mesh's centre is 6.9 % above the
    benchmark's mesh 2 (2.833 vs 2.651 mm; mesh 1 2.741) and mesh 2 extrapolates a further
    5-10 % down (the refinement sequence is not in the asymptotic range: 13-18 % from this
    mesh), and the 3D pair is 4 % stiffer than the plane LTCA under the aligned load at
    this position (mesh 2 STE ratio 0.958), which a foundation's centre follows. The face
    coupling alone (the tooth plate, the blank slice by slice) does not meet it: measured
    1.558 against 2.833 mm (-45 %): the blank's own spread along the face is what it
    lacks (``body_spread = "3d"``, next test; 0006). Checked as a miss so that a change
    of the plain coupling that closes the gap shows up here."""
    d, g = run
    assert g[True][0]["zc"] < 0.8 * d[0]["zc"]


def test_body_spread_3d_load_centre_within_tolerance_of_3d(run):
    """With the blank's whole share of the compliance spread along the face by its own 3D
    response (``body_spread = "3d"``: a tooth's root force and root couple each with its
    own shape) and the face coupling, the load centre is where the 3D contact run puts it,
    to the tolerance argued in the test above (20 %: this coarse mesh's centre 6.9 %
    above the finest mesh's, which extrapolates 5-10 % lower, and the 3D pair's 4 %
    stiffness bias), and beyond the rotation-only spread's. Measured (geardyn side): 2.30
    mm against this mesh's 2.83 mm (15 slices; -19 %: within the tolerance by little, the
    coarse 3D mesh being the far one), 2.32 mm against mesh 2's 2.65 mm (-12 %; about
    0.93-0.97 of its extrapolated 2.4-2.5 mm); the rotation-only spread 2.06 mm."""
    d, g = run
    assert g["3d"][0]["zc"] == pytest.approx(d[0]["zc"], rel=0.20)
    assert g["3d"][0]["zc"] > g["spread"][0]["zc"]
