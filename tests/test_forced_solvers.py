"""Forced-response solvers and combinations checked against independent computations.

- Modal summation with every mode against a direct solve of (K - w^2 M + i w C) X = F with
  C = M Phi diag(2 zeta w) Phi^T M, the damping matrix modal damping implies: the two are
  algebraically identical, so they agree to round-off (1e-6 relative asked, 1e-9 seen).
- Rayleigh damping: modal with zeta_s = a/(2 w_s) + b w_s/2 against the direct solve with
  the sparse C = a M + b K (exact: Rayleigh damping is proportional).
- Time-domain peak against a brute-force sampled maximum of the summed signal.
"""

from pathlib import Path

import numpy as np
import pytest

from geardyn.deck import load_gearbox
from geardyn.dynamics import combine as cmb
from geardyn.dynamics.forced import forced_response
from geardyn.dynamics.harmonic import modal_damping_coefficients
from geardyn.dynamics.modal import solve_modes
from geardyn.dynamics.spectra import campbell_crossings, frf
from geardyn.fe.system import build_system

EX = Path(__file__).resolve().parents[1] / "examples" / "draca2006"
SPEEDS = np.linspace(500, 9000, 40) * 2 * np.pi / 60


@pytest.fixture(scope="module")
def bench():
    gb = load_gearbox(EX / "benchmark-consistent.toml")
    system = build_system(gb)
    return gb, system, solve_modes(system)


def _rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def test_modal_summation_equals_direct_solve(bench):
    gb, system, modes = bench
    m = forced_response(gb, system, modes, speeds=SPEEDS, solver="modal")
    d = forced_response(gb, system, modes, speeds=SPEEDS, solver="direct")
    assert _rel(m.Y, d.Y) < 1e-6


def test_truncated_modal_summation_error(bench):
    """With fewer modes the error grows; the closing note states it. 40 of 126 modes
    (up to ~2.6x the highest excitation frequency) keep the DTE within a few per cent."""
    gb, system, modes = bench
    d = forced_response(gb, system, modes, speeds=SPEEDS, solver="direct")
    errs = {}
    for n in (20, 40, 80):
        m = forced_response(gb, system, modes, speeds=SPEEDS, n_modes=n)
        i = m.outputs.index("dte:m12")
        errs[n] = _rel(m.Y[:, :, i], d.Y[:, :, i])
    assert errs[20] > errs[40] > errs[80]
    assert errs[40] < 0.1


def test_rayleigh_damping_modal_equals_direct():
    import dataclasses

    gb = load_gearbox(EX / "benchmark-consistent.toml")
    gb = dataclasses.replace(gb, response=dataclasses.replace(gb.response, rayleigh=(20.0, 2e-6)))
    system = build_system(gb)
    modes = solve_modes(system)
    m = forced_response(gb, system, modes, speeds=SPEEDS, solver="modal")
    d = forced_response(gb, system, modes, speeds=SPEEDS, solver="direct")
    assert _rel(m.Y, d.Y) < 1e-6


def test_time_peak_equals_brute_force_maximum():
    """Commensurate orders 30 and 15 (and their harmonics) with random complex amplitudes:
    the Newton-polished peak equals a 200,000-point sampled maximum over the period to the
    sampling resolution (relative 1e-6), and never falls below it."""
    rng = np.random.default_rng(3)
    n = cmb.harmonic_numbers([30, 15, 60, 45])
    assert n.tolist() == [2, 1, 4, 3]
    Y = rng.normal(size=(7, 4, 2)) + 1j * rng.normal(size=(7, 4, 2))
    peaks, exact = cmb.time_peak(Y, n)
    assert exact
    t = np.linspace(0, 2 * np.pi, 200_000, endpoint=False)
    E = np.exp(1j * np.outer(n, t))
    y = np.einsum("pec,et->pct", Y, E).real
    brute = np.sqrt((y**2).sum(axis=1)).max(axis=1)
    assert np.all(peaks >= brute * (1 - 1e-12))
    np.testing.assert_allclose(peaks, brute, rtol=1e-6)


def test_single_order_peak_is_its_amplitude():
    """One harmonic: the time peak of a scalar is |Y|; all combinations agree."""
    Y = np.array([[[3 - 4j]]])
    assert cmb.time_peak(Y, np.array([1]))[0][0] == pytest.approx(5.0, rel=1e-12)
    assert cmb.draca2006_sum(Y)[0] == pytest.approx(5.0)
    assert cmb.largest_order(Y)[0] == pytest.approx(5.0)


def test_frf_matches_direct_solve(bench):
    """Receptance g1:theta_z / unit moment at g1 (thesis Fig. 4.5) by modal summation
    against a dense direct solve at a few frequencies."""
    gb, system, modes = bench
    c = modal_damping_coefficients(modes, 0.035)
    f = np.array([300.0, 991.0, 2010.0, 4000.0])
    H = frf(system, modes, c, "g1:theta_z", ["g1:theta_z", "g2:theta_z"], f)
    K, M = system.K.toarray(), system.M.toarray()
    MP = M @ modes.shapes
    C = (MP * c) @ MP.T
    i = system.dofmap.index("g1:theta_z")
    j = system.dofmap.index("g2:theta_z")
    for k, fk in enumerate(f):
        w = 2 * np.pi * fk
        rhs = np.zeros(system.n_dof)
        rhs[i] = 1.0
        x = np.linalg.solve(K - w * w * M + 1j * w * C, rhs)
        np.testing.assert_allclose(H[k], [x[i], x[j]], rtol=1e-8)


def test_campbell_crossings(bench):
    """Each crossing lies on its order line: per_rev * rpm / 60 equals the natural
    frequency; the benchmark's mode 7 (about 2000 Hz) meets mesh 1-2 near 4000 rpm."""
    gb, system, modes = bench
    fr = forced_response(gb, system, modes, speeds=SPEEDS[:2])
    cr = campbell_crossings(modes, fr.excitations, 100, 10000)
    assert cr and all(np.isclose(float(next(e.per_rev for e in fr.excitations
                                             if e.mesh == c.mesh)) * c.rpm / 60,
                                 c.frequency_hz) for c in cr)
    near = [c for c in cr if c.mesh == "m12" and c.mode == 7]
    assert near and 3900 < near[0].rpm < 4200


def test_draca2006_groups_at_once_equal_one_group_at_a_time(bench):
    """``combined_groups`` sums groups of one or two outputs (scalars; x and y of a bearing)
    for every group at once: checked bit for bit against the one-group-at-a-time sum it
    replaces (``combined``, thesis eq 3.7.19 per group), on the benchmark's own response.
    Exact: a column plus zero, and a + b, round the same as the per-group sum."""
    gb, system, modes = bench
    fr = forced_response(gb, system, modes, speeds=SPEEDS)
    groups = [[o] for o in fr.outputs] + [
        [f"bearing:{b}:x", f"bearing:{b}:y"] for b in fr.elements("bearing")]
    at_once = fr.combined_groups(groups, "draca2006")
    one_by_one = np.stack([fr.combined(g, "draca2006") for g in groups], axis=1)
    assert np.array_equal(at_once, one_by_one)
    three = [[f"bearing:{b}:x", f"bearing:{b}:y", f"bearing:{b}:z"]
             for b in fr.elements("bearing")]  # the general path, wider groups
    assert np.array_equal(fr.combined_groups(three, "draca2006"),
                          np.stack([fr.combined(g, "draca2006") for g in three], axis=1))


def test_modal_sum_against_extended_precision(bench):
    """modal_response's per-load products (denominators over G_s, one reciprocal, a real
    product) against the same modal sum (thesis eq 3.7.19) evaluated term by term in
    long double (64-bit mantissa, an independent evaluation of the same formula) over the
    same modes each load excites. Bound: each term carries at most eps / (2 zeta) of
    rounding (1.6e-15 at zeta = 0.035, docs/decisions/0007), summed over ~100 modes, so
    1e-13 of each curve's peak; measured 2.7e-15 (benchmark-consistent, 500 speeds)."""
    from geardyn.dynamics.excitation import excitations
    from geardyn.dynamics.harmonic import excitation_matrix, modal_response, standard_outputs

    gb, system, modes = bench
    exc = excitations(gb, system)
    F = excitation_matrix(exc)
    L = standard_outputs(system).L
    speeds = np.linspace(100, 10000, 500) * 2 * np.pi / 60
    omega = speeds[:, None] * np.array([float(e.per_rev) for e in exc])[None, :]
    c = modal_damping_coefficients(modes)
    Y = modal_response(modes, c, L, F, omega)
    for e, (err, ref, _) in enumerate(_long_double_sums(modes, c, L, F, omega, Y)):
        peak = ref.max(axis=0)
        assert np.all(err.max(axis=0) <= 1e-13 * peak), (e, (err.max(axis=0) / peak).max())


def _long_double_sums(modes, c, L, F, omega, Y):
    """Per load, (speed, output) arrays: the error of ``Y`` against the modal sum taken
    term by term in long double over the modes the load excites, that sum's magnitude,
    and the sum of its terms' magnitudes (what the rounding of the terms scales with)."""
    P = modes.project(np.hstack([F.real, F.imag, L.T]))
    n_e = F.shape[1]
    G, LP = P[:, :n_e] + 1j * P[:, n_e:2 * n_e], P[:, 2 * n_e:].T
    w2 = np.where(modes.rigid, 0.0, modes.omega2)
    ld = np.longdouble
    out = []
    for e in range(n_e):
        g = np.abs(G[:, e])
        k = g > 1e-12 * g.max()
        om = omega[:, e].astype(ld)[:, None]
        z = w2[k].astype(ld)[None, :] - om * om + 1j * (c[k].astype(ld)[None, :] * om)
        h = G[k, e].astype(np.clongdouble)[None, :] / z  # (speed, mode)
        ref = h @ LP[:, k].T.astype(ld)
        terms = np.abs(h) @ np.abs(LP[:, k].T).astype(ld)
        out.append((np.abs(Y[:, e, :] - ref).astype(float), np.abs(ref).astype(float),
                    terms.astype(float)))
    return out


@pytest.mark.parametrize("n_speeds", [0, 1, 63, 64, 65, 130])
@pytest.mark.parametrize("loads", [1, 2])
def test_modal_sum_over_any_number_of_speeds(bench, n_speeds, loads):
    """The modal sum runs in blocks of SPEED_BLOCK (64) speeds: none, one, a block less
    one, one block, a block and one, two blocks and two, for one load and for two, give
    the (speed, load, output) array of the modal sum taken term by term in long double.
    Bound: each of the ~100 terms carries at most eps / (2 zeta) = 1.6e-15 of rounding
    and the sum ~100 eps more, so 1e-13 of the sum of the terms' magnitudes at each speed
    (a single speed's sum may cancel: the curve-peak bound of
    test_modal_sum_against_extended_precision needs a range of speeds)."""
    from geardyn.dynamics.excitation import excitations
    from geardyn.dynamics.harmonic import excitation_matrix, modal_response, standard_outputs

    gb, system, modes = bench
    exc = excitations(gb, system)[:loads]
    F = excitation_matrix(exc)
    L = standard_outputs(system).L
    speeds = np.linspace(100, 10000, n_speeds) * 2 * np.pi / 60
    omega = speeds[:, None] * np.array([float(e.per_rev) for e in exc])[None, :]
    c = modal_damping_coefficients(modes)
    Y = modal_response(modes, c, L, F, omega)
    assert Y.shape == (n_speeds, loads, L.shape[0])
    for err, _, terms in _long_double_sums(modes, c, L, F, omega, Y):
        assert np.all(err <= 1e-13 * terms), (err / terms).max()
