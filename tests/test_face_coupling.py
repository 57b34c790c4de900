"""Slice coupling along the face (issue 12; docs/decisions/0006-face-coupling.md).

References: the closed-form Green's function of the reduced tooth plate (a beam on a
Winkler foundation with a Pasternak shear layer, Pasternak 1954) on an infinite face,
W(z) = (F/k) (1/pi) int_0^inf cos(xi z) / (1 + lambda^2 xi^2 + mu^4 xi^4) d xi, evaluated
by quadrature independently of the finite-difference matrix; the uncoupled thin-slice
LTCA for a uniform load (the coupling must not change it); ISO 6336-1 method C (clause 7)
for the interior of a linearly mismatched face.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from geardyn.contact.face import (
    blank_coupling_matrix,
    blank_length,
    coupling_lengths,
    coupling_matrix,
)
from ltca_pairs import SLICES, B, ltca_cache  # noqa: F401 (autouse fixture)
from ltca_pairs import run_ltca as _run
from ltca_pairs import thesis_pair as _pair

DECKS = Path(__file__).resolve().parents[1] / "examples" / "draca2006"








def test_coupling_matrix_against_the_foundation_greens_function():
    """A unit load on the middle slice of a long face: G[:, m] / dz against the closed
    form of the infinite foundation (quadrature). Tolerance 1 % of the peak: the
    finite-difference error at dz = h/20 (second order; 0.11 % observed), the face long
    enough (30 h) that the free ends do not reach the middle."""
    h, nu = 2.5e-3, 0.292
    lam, mu = coupling_lengths(h, nu)
    dz = h / 20
    n = 601
    G = coupling_matrix(n, dz, h, nu)
    m = n // 2

    def g(z):
        def f(xi):
            return 1.0 / (1 + (lam * xi) ** 2 + (mu * xi) ** 4)
        if z == 0:
            return quad(f, 0, np.inf)[0] / math.pi
        return quad(f, 0, np.inf, weight="cos", wvar=z)[0] / math.pi  # Fourier integral

    for k in (0, 10, 20, 40, 80):
        assert G[m + k, m] / dz == pytest.approx(g(k * dz), abs=0.01 * g(0.0)), k
    np.testing.assert_allclose(G.sum(axis=1), 1.0, atol=1e-9)
    np.testing.assert_allclose(G, G.T, atol=1e-15)
    assert np.linalg.eigvalsh(G).min() > 0


def test_uniform_load_is_unchanged():
    """Aligned spur pair: the load is uniform along the face, so the coupled LTCA equals
    the thin-slice one (1e-9: rounding of the same solution)."""
    pair = _pair(0.0)
    a, c = _run(pair), _run(pair, face_coupling=True)
    np.testing.assert_allclose(c.ste, a.ste, rtol=1e-9)
    np.testing.assert_allclose(c.ste_teeth, a.ste_teeth, rtol=1e-9)
    np.testing.assert_allclose(c.loads, a.loads, rtol=0, atol=1e-9 * a.loads.max())


def test_misaligned_spur_interior_keeps_the_linear_distribution():
    """A linear mismatch on the coupled face: away from the ends (beyond 3 lambda) the
    foundation's added terms vanish on a linear deflection, so the face load stays the
    uncoupled one, which is ISO 6336-1 method C's linear distribution
    (tests/test_ltca_misalignment.py) to 1 % (Weber's non-linear flattening makes the
    deflection not exactly linear); the loaded end carries more than uncoupled (the shear
    layer's end reaction), the unloaded end less."""
    pair = _pair(0.0)
    f = 10e-6
    a, c = _run(pair, misalignment=f), _run(pair, misalignment=f, face_coupling=True)
    lam, _ = coupling_lengths(pair[0].pitch_radius - pair[0].root_radius, 0.292)
    inner = np.abs(a.slice_z) < B / 2 - 3 * lam
    assert inner.sum() >= 3
    np.testing.assert_allclose(c.face_load()[inner], a.face_load()[inner], rtol=1e-2)
    assert c.face_load()[-1] > 1.03 * a.face_load()[-1]
    assert c.face_load()[0] < 0.97 * a.face_load()[0]
    assert c.k_hbeta > a.k_hbeta
    assert c.loads.sum(axis=(1, 2)) == pytest.approx(np.full(12, c.force))


def test_helical_first_harmonic_with_coupling():
    """The thesis helical pair (helical-pair.toml, 24 positions): coupling spreads the
    load of the contact lines' ends over neighbouring slices and lowers the first STE
    harmonic (0.53 -> 0.33 um observed; the issue's independent 3D contact FE run puts the
    cut at about half; no tighter reference here, so the check is the direction and a
    cut between 20 % and 60 %)."""
    import geardyn
    from geardyn.model.ltca_handover import mesh_ltca

    gb = geardyn.load(DECKS / "helical-pair.toml").gearbox
    plain = mesh_ltca(gb, "m12")
    coupled = mesh_ltca(gb, "m12", face_coupling=True)
    h0, h1 = plain.harmonics()[0], coupled.harmonics()[0]
    assert 0.4 * h0 < h1 < 0.8 * h0
    # the deck key reaches the LTCA
    gb2 = geardyn.load(DECKS / "helical-pair.toml",
                       ["meshes.m12.ltca.face_coupling=true"]).gearbox
    assert gb2.meshes["m12"].ltca.face_coupling
    assert mesh_ltca(gb2, "m12").harmonics()[0] == pytest.approx(h1, rel=1e-12)


def test_blank_spread_against_the_closed_form_with_free_ends():
    """The blank's rotation along the face solves theta - lambda_b^2 theta'' = m / k_p
    with free ends (no axial torque at the faces; geardyn.contact.face). For a linearly
    varying load m / k_p = 1 + a (2 z / b - 1) the closed form is
    1 + a [(2 z / b - 1) - (2 lambda / b) sinh((z - b/2) / lambda) / cosh(b / (2 lambda))];
    the discrete G_b applied to the slice loads must meet it at the slice centres to the
    finite differences' second order: 1e-4 of the mean at 400 slices (observed error
    falls 4x per halving), with rows summing to one (a uniform load: the plane value)."""
    b, r_h, r_r, a = 0.015, 0.0125, 0.0275, 0.6
    lam = blank_length(r_h, r_r)
    errs = []
    for n in (100, 200, 400):
        dz = b / n
        z = (np.arange(n) + 0.5) * dz
        load = 1.0 + a * (2 * z / b - 1)
        exact = 1.0 + a * ((2 * z / b - 1) - (2 * lam / b) * np.sinh((z - b / 2) / lam)
                           / np.cosh(b / (2 * lam)))
        G = blank_coupling_matrix(n, dz, r_h, r_r)
        np.testing.assert_allclose(G.sum(axis=1), 1.0, atol=1e-9)
        errs.append(np.abs(G @ load - exact).max())
    assert errs[-1] < 1e-4
    assert errs[0] / errs[1] > 3.5 and errs[1] / errs[2] > 3.5


def test_blank_length_tends_to_the_wall_thickness_of_a_thin_tube():
    """A thin tube (wall t << r): lambda_b^2 = (r_r^4 - r_h^4)(1/r_h^2 - 1/r_r^2)/8 tends
    to t^2 (shear lag over the wall thickness), the closed-form limit; 1e-3 at t/r =
    1e-3 (the next term is of order t/r)."""
    r, t = 0.05, 0.05e-3
    assert blank_length(r, r + t) == pytest.approx(t, rel=1e-3)
    with pytest.raises(ValueError, match="held radius"):
        blank_length(0.03, 0.02)


def test_body_spread_keeps_a_uniform_load_and_moves_a_misaligned_load_to_the_end():
    """Aligned spur pair: the load is uniform along the face, so spreading the bodies'
    rotation changes nothing (1e-9, rounding). Misaligned spur pair (15 um): the body's
    share of the compliance no longer resists the tilting part of the load slice by slice,
    so the load centre moves towards the loaded end, the way an independent 3D contact run
    of this pair puts it (docs/decisions/0006-face-coupling.md, "Misaligned pair against
    3D contact": 3D 2.65 mm on its finest mesh at position 21 and ~63 N m; uncoupled
    slices 1.38, spread 1.84 mm; face coupling 1.56, both 2.06 mm): checked as the
    ordering, the 3D value being only partly reached."""
    pair = _pair(0.0)
    a, c = _run(pair), _run(pair, body_spread=True)
    np.testing.assert_allclose(c.ste, a.ste, rtol=1e-9)
    np.testing.assert_allclose(c.loads, a.loads, rtol=0, atol=1e-9 * a.loads.max())

    def centre(r):
        w = r.face_load()
        return float(w @ r.slice_z / w.sum())

    plain = _run(pair, misalignment=15e-6)
    spread = _run(pair, misalignment=15e-6, body_spread=True)
    both = _run(pair, misalignment=15e-6, body_spread=True, face_coupling=True)
    coupled = _run(pair, misalignment=15e-6, face_coupling=True)
    assert 0 < centre(plain) < centre(spread) < centre(both) < 2.65e-3
    assert centre(coupled) < centre(both)
    assert spread.k_hbeta > plain.k_hbeta



def test_rigid_blank_section_isolates_the_blank_share():
    """``GearSection.body_factor``: the body annulus' modulus times the factor, the teeth
    at E. Reference: the limits of the same plane FE model. Factor 1 is the model itself
    (the same cache key and coefficients); a rigid blank (factor 1e3) leaves the root
    circle without rotation (below 1e-2 of the elastic blank's) and the tooth coefficient
    smaller, by the blank's share of the compliance (thesis pinion on a 12.5 mm bore
    radius: 0.74 at mid-flank, 0006), checked only for its order (0.5-0.95: the blank must
    take a large part of it, the teeth the rest)."""
    import dataclasses

    from geardyn.contact.compliance import influence, section_of

    g = _pair(0.0)[0]
    sec = section_of(g, 0.0125, 207e9, 0.292)
    assert dataclasses.replace(sec, body_factor=1.0).key(1) == sec.key(1)
    assert dataclasses.replace(sec, body_factor=1e3).key(1) != sec.key(1)
    full = influence(sec)
    rigid = influence(dataclasses.replace(sec, body_factor=1e3))
    o, i = full.offsets.index(0), len(full.radii) // 2
    assert abs(rigid.theta_root).max() < 1e-2 * abs(full.theta_root).max()
    share = 1.0 - rigid.C[o, i, o, i] / full.C[o, i, o, i]
    assert 0.5 < share < 0.95


@pytest.mark.slow
def test_body_spread_3d_keeps_a_uniform_load_and_moves_the_load_to_the_loaded_end():
    """``body_spread = "3d"``: the blank's whole share of the plane compliance (less the
    rigid-blank section's) spread with the blank's 3D response along the face, rows
    summing to one. Aligned spur pair: unchanged (1e-9, rounding: the load is uniform along
    the face). Misaligned (15 um): the load centre moves further to the loaded end than
    with the rotation-only spread (the 3D contact run's centre is 2.65 mm; the order is
    checked here, the value against the 3D run in tests/test_misaligned_ccx.py)."""
    pair = _pair(0.0)
    a, c = _run(pair), _run(pair, body_spread="3d")
    np.testing.assert_allclose(c.ste, a.ste, rtol=1e-9)
    np.testing.assert_allclose(c.loads, a.loads, rtol=0, atol=1e-9 * a.loads.max())
    assert c.body_spread == "3d"

    def centre(r):
        w = r.face_load()
        return float(w @ r.slice_z / w.sum())

    rot = _run(pair, misalignment=15e-6, body_spread=True)
    full = _run(pair, misalignment=15e-6, body_spread="3d")
    assert centre(rot) < centre(full) < 3.0e-3


def test_blank_share_split_into_root_force_and_couple():
    """``ltca._blank_share_parts``: a tooth's plane blank share on itself (the section's
    compliance less the rigid-blank section's) read as the rim's response under a rigid
    tooth to the tooth's root resultant (tangential force and couple about the root
    circle's point on the tooth axis), a 2 x 2 flexibility fitted by least squares over
    the flank rows. The rigid-tooth picture holds if the fit is close: rms residual under
    2 % of the block's peak on both thesis gears (measured 0.95 % pinion, 0.44 % wheel).
    The parts add back to the share exactly, nothing is split off between teeth, and the
    couple's part grows with the load's height above the root circle (its arm): on the
    pinion (measured) 19 % of the share 1.8 mm above the root circle, 61 % at 4.5 mm,
    which is why its own, narrow, face shape matters (0006, "The blank share's couple")."""
    import dataclasses

    from geardyn.contact.compliance import influence, section_of
    from geardyn.contact.ltca import _blank_share_parts

    for g in _pair(15.0):
        sec = section_of(g, 0.0125, 207e9, 0.292)
        full = influence(sec)
        Cb = full.C - influence(dataclasses.replace(sec, body_factor=1e3)).C
        rest, cross, couple, err = _blank_share_parts(sec, full, Cb)
        assert err < 0.02
        np.testing.assert_allclose(rest + cross + couple, Cb, rtol=0,
                                   atol=1e-12 * abs(Cb).max())
        o = full.offsets.index(0)
        assert not couple[o, :, o + 1, :].any() and not cross[o + 1, :, o, :].any()
        share = np.diag(couple[o, :, o, :])[1:] / np.diag(Cb[o, :, o, :])[1:]
        assert (np.diff(share) > 0).all()
        if g.teeth == 30:
            assert share[-1] > 0.4 and share[0] < 0.1
