"""The gear body's out-of-plane (axial) compliance in the LTCA (issue 12, step 5;
``geardyn.contact.body``): a 3D FE model of the blank held at its bore, loaded by the
helical mesh's axial force at the root of the loaded tooth.

References: Kirchhoff's axisymmetric annular plate clamped at the inner edge, free at the
outer one, with a uniform line load on the outer edge (the plate equation integrated in
closed form, Timoshenko & Woinowsky-Krieger 1959, ch. 3), for a thin blank; superposition
(the body term is tan(beta_b)^2 c(d) per contact pair) for the bounds on the STE change;
a spur pair has no axial force, so nothing may change.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

import geardyn
from geardyn.contact.body import Blank, _solve, axial_compliance
from geardyn.model.ltca_handover import mesh_ltca
from ltca_pairs import ltca_cache  # noqa: F401 (autouse: a private compliance cache)

DECKS = Path(__file__).resolve().parents[1] / "examples" / "draca2006"




def _plate_edge_deflection(a, b, t, E, nu, P=1.0):
    """Outer-edge deflection of a Kirchhoff annular plate (inner radius a clamped, outer
    radius b free) under a total axial load P spread uniformly along the outer edge:
    D d/dr[(1/r) d(r phi)/dr] = P / (2 pi r) with phi = dw/dr, phi(a) = 0, M_r(b) = 0."""
    D = E * t**3 / (12 * (1 - nu**2))
    k = P / (2 * math.pi * D)

    def part(r):  # phi = k (r/2 ln r - r/4) + A r/2 + B/r
        return np.array([r / 2, 1 / r]), k * (r / 2 * math.log(r) - r / 4)

    def dpart(r):
        return np.array([0.5, -1 / r**2]), k * (0.5 * math.log(r) + 0.25)

    ca, fa = part(a)
    cb, fb = part(b)
    dcb, dfb = dpart(b)
    A, B = np.linalg.solve(np.array([ca, dcb + nu * cb / b]),
                           -np.array([fa, dfb + nu * fb / b]))
    return abs(quad(lambda r: k * (r / 2 * math.log(r) - r / 4) + A * r / 2 + B / r, a, b)[0])


@pytest.mark.slow
def test_blank_model_against_the_annular_plate():
    """A thin blank (t/(b - a) = 1/15) under a uniform ring load: the 3D FE mean axial edge
    displacement against Kirchhoff's plate. The fully integrated quadratic hexahedra
    converge from the stiff side (polygonal circle, four elements radially at refine 1):
    measured 0.966 of Kirchhoff at refine 1, 0.993 at refine 2 (153 s, not run here);
    transverse shear, which Kirchhoff leaves out, puts the exact 3D value about
    (t/L)^2 ~ 0.5 % above it. So refine 1 must lie below the plate value and within 5 %
    of it. (Before the stiffness was fully integrated, 2 x 2 x 2 points, refine 1 read
    0.991: spurious zero-energy modes made the coarse mesh softer; see 0006.)"""
    a, b, t, E, nu = 0.010, 0.040, 0.002, 207e9, 0.3
    fe = _solve(Blank(8, a, b, t, E, nu), 1, ring=True)[0]
    ratio = fe / _plate_edge_deflection(a, b, t, E, nu)
    assert 0.95 < ratio < 1.0


def test_spur_pair_unchanged():
    """No axial force on a spur pair: identical results."""
    gb = geardyn.load(DECKS / "spur-pair.toml").gearbox
    a, c = mesh_ltca(gb, "m12", positions=12), mesh_ltca(gb, "m12", positions=12,
                                                         body_axial=True)
    np.testing.assert_array_equal(a.ste, c.ste)


@pytest.mark.slow
def test_helical_pair_body_compliance():
    """The thesis helical pair (bores 12.5 mm): the hub-to-hub STE grows, the teeth-only
    STE is untouched (the body term is body, not teeth); by superposition the mean STE
    grows by between tan(beta_b)^2 c(1) F and tan(beta_b)^2 c(0) F (every pair of
    loaded contacts is 0 or 1 pitch apart on at least one tooth, and c falls with the
    distance). Observed: mean STE 17.27 -> 20.20 um, first harmonic 0.528 -> 0.507 um."""
    gb = geardyn.load(DECKS / "helical-pair.toml").gearbox
    plain = mesh_ltca(gb, "m12")
    body = mesh_ltca(gb, "m12", body_axial=True)
    np.testing.assert_array_equal(body.ste_teeth, plain.ste_teeth)
    g1, g2 = (gb.gears[n].geometry for n in ("g1", "g2"))
    tb2 = math.tan(g1.base_helix_angle) ** 2
    c = sum(axial_compliance(Blank(g.teeth, 0.0125, g.root_radius, g.face_width, 207e9,
                                   0.292)) for g in (g1, g2))
    assert c[0] > c[1] > c[2] > 0
    d = body.ste.mean() - plain.ste.mean()
    assert tb2 * c[1] * plain.force < d < tb2 * c[0] * plain.force
    # the deck key
    gb2 = geardyn.load(DECKS / "helical-pair.toml", ["meshes.m12.ltca.body_axial=true"]).gearbox
    assert gb2.meshes["m12"].ltca.body_axial
    assert gb2.meshes["m12"].stiffness < gb.meshes["m12"].stiffness


def test_tangential_face_influence_of_a_ring_is_lame_torsion():
    """``tangential_face_influence(..., ring=True)``: a tangential traction over the whole
    root cylinder of strip j, read over strip i. Summed over the strips (a uniform
    traction) it is the torsion of an annulus held at its bore, exact in 3D as in the
    plane (u_theta(r) independent of z, Lame / Timoshenko & Goodier): the rim moves by
    r_r^2 (1/r_h^2 - 1/r_r^2) / (4 pi G b) per newton. Tolerance 1 %: the quadratic
    elements' discretisation of the 1/r field over three elements (observed 0.1 %).
    Reciprocity: symmetric to 1e-6."""
    import math

    import numpy as np

    from geardyn.contact.body import Blank, tangential_face_influence

    bl = Blank(20, 0.008, 0.02, 0.012, 2.1e11, 0.3)
    n = 4
    u = tangential_face_influence(bl, n, ring=True)
    G = bl.E / (2 * (1 + bl.nu))
    want = bl.root_radius**2 * (1 / bl.bore_radius**2 - 1 / bl.root_radius**2) / (
        4 * math.pi * G * bl.face_width)
    np.testing.assert_allclose(u.sum(axis=1) / n, want, rtol=1e-2)
    np.testing.assert_allclose(u, u.T, rtol=1e-6, atol=1e-9 * abs(u).max())


def test_face_spread_between_teeth_flattens_with_their_distance(tmp_path):
    """``face_spread_matrices``: per tooth distance d the blank's along-face shape (a load
    on tooth 0, read on tooth d's arc). Each symmetric (reciprocity, with the blank's mirror
    symmetry) with rows summing to one (a uniform load keeps the plane value); S[0] is
    ``face_spread_matrix``; and further from the load the response is spread more evenly
    along the face (Saint-Venant: what reaches another tooth has passed through the
    blank), so the peak-to-lowest ratio of the middle row falls with d. Measured on the
    thesis pinion (15 slices): 0.16 / 0.085 / 0.069 at the diagonal for d = 0, 1, 2."""
    from geardyn.contact.body import OFFSETS, Blank, face_spread_matrices, face_spread_matrix

    bl = Blank(20, 0.01, 0.02, 0.01, 2.1e11, 0.3)
    S = face_spread_matrices(bl, 5, cache=tmp_path)
    assert S.shape == (OFFSETS, 5, 5)
    np.testing.assert_allclose(S.sum(axis=2), 1.0, atol=1e-12)
    np.testing.assert_allclose(S, np.swapaxes(S, 1, 2), atol=1e-15)
    np.testing.assert_array_equal(S[0], face_spread_matrix(bl, 5, cache=tmp_path))
    ratio = [s[2].max() / s[2].min() for s in S]
    assert ratio[0] > ratio[1] > ratio[2] > 1.0


def test_root_couple_spreads_along_the_face_far_less_than_the_root_force(tmp_path):
    """``root_spread_matrices``: the blank's along-face shapes of a tooth's root force (S[0])
    and root couple (S[2]). Each symmetric (reciprocity, with the blank's mirror symmetry)
    with rows summing to one (a uniform load keeps the plane value). A couple on the root
    arc of one strip is nearly self-equilibrated locally (Saint-Venant: its field decays
    over about the arc's width, a pitch), while the force's part includes the blank's
    torsion, which spreads over the whole face: so the couple's shape is the narrower, on
    every strip. Thesis pinion, 15 slices (measured; docs 0006 "The blank share's couple"):
    middle row, neighbour / own strip 0.41 for the couple against 0.63 for the force."""
    from geardyn.contact.body import Blank, face_spread_matrix, root_spread_matrices

    bl = Blank(20, 0.01, 0.02, 0.01, 2.1e11, 0.3)
    n = 5
    S = root_spread_matrices(bl, n, cache=tmp_path)
    assert S.shape == (3, n, n)
    np.testing.assert_allclose(S.sum(axis=2), 1.0, atol=1e-12)
    np.testing.assert_allclose(S, np.swapaxes(S, 1, 2), atol=1e-15)
    # the force's shape is face_spread_matrix's (same load, same reading)
    np.testing.assert_array_equal(S[0], face_spread_matrix(bl, n, cache=tmp_path))
    assert (np.diag(S[2]) > np.diag(S[0])).all()
    assert S[2][n // 2, 0] < 0.5 * S[0][n // 2, 0]
