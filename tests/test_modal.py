"""Modal solver: dense and sparse paths agree, modes are mass-normalised eigenpairs,
rigid-body modes are detected, and a 50,000-DOF ten-shaft model solves."""

import sys
from pathlib import Path

import numpy as np

from geardyn.deck import parse_deck, to_gearbox
from geardyn.dynamics.modal import solve_modes
from geardyn.fe.system import build_system

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples" / "large"))
from ten_shafts import ten_shaft_deck  # noqa: E402


def _check_eigenpairs(system, modes, tol):
    """Residual ||K phi - w^2 M phi|| / ||K phi|| and M-orthonormality."""
    K, M, V = system.K, system.M, modes.shapes
    G = V.T @ (M @ V)
    assert np.abs(G - np.eye(V.shape[1])).max() < tol
    for k in range(V.shape[1]):
        if modes.rigid[k]:
            continue
        r = K @ V[:, k] - modes.omega2[k] * (M @ V[:, k])
        assert np.linalg.norm(r) <= tol * np.linalg.norm(K @ V[:, k])


def test_sparse_and_dense_agree():
    """Shift-invert Lanczos against dense eigh on the same 1,800-DOF model: the two
    algorithms are independent, so 1e-8 relative is round-off."""
    system = build_system(to_gearbox(parse_deck(ten_shaft_deck(28))))
    assert 1500 < system.n_dof < 2000
    d = solve_modes(system, count=15, dense=True)
    s = solve_modes(system, count=15, dense=False)
    np.testing.assert_allclose(s.frequencies_hz[1:], d.frequencies_hz[1:], rtol=1e-8)
    assert d.rigid.sum() == s.rigid.sum() == 1
    _check_eigenpairs(system, d, 1e-8)
    _check_eigenpairs(system, s, 1e-8)


def test_fifty_thousand_dof_model_lowest_30_modes():
    """Ten shafts, nine helical meshes, 50,040 DOF: the sparse path returns 30 modes,
    one rigid (the train's rotation), as accurate eigenpairs. (Measured: build ~1.7 s,
    modes ~0.6 s on the 2-core machine; timing lives in benchmarks/, not here.)"""
    system = build_system(to_gearbox(parse_deck(ten_shaft_deck(833))))
    assert system.n_dof >= 50_000
    modes = solve_modes(system, count=30)
    assert modes.shapes.shape == (system.n_dof, 30)
    assert modes.rigid.sum() == 1
    assert np.all(np.diff(modes.frequencies_hz) >= 0)
    _check_eigenpairs(system, modes, 1e-6)


def test_factored_modes_are_dsyevd_s():
    """The dense lumped-mass solution in factored form (dsytrd, dstevd, the reflectors
    applied on demand: geardyn.dynamics.modal.Tridiagonal) gives LAPACK dsyevd's
    eigenvalues and mass-normalised shapes bit for bit (the same blocked reduction,
    divide and conquer and back-transformation), and its projection Phi^T R without
    forming Phi agrees with the formed shapes to round-off (1e-13 of the largest entry;
    observed ~1e-15)."""
    import scipy.linalg as la

    from geardyn.deck import load_gearbox

    gb = load_gearbox(Path(__file__).parent.parent / "examples/draca2006/benchmark.toml")
    system = build_system(gb)
    modes = solve_modes(system)
    assert modes._shapes is None  # factored until the shapes are asked for
    s = 1.0 / np.sqrt(system.M.diagonal())
    w2, v = la.eigh(system.K.toarray() * s[:, None] * s[None, :], driver="evd")
    assert np.array_equal(modes.omega2, w2)
    R = np.random.default_rng(3).standard_normal((system.n_dof, 7))
    P = modes.project(R)
    assert np.array_equal(modes.shapes, v * s[:, None])
    ref = modes.shapes.T @ R
    assert np.abs(P - ref).max() <= 1e-13 * np.abs(ref).max()
    # the first 10 of them: the reflectors applied to 10 columns (BLAS blocks them
    # otherwise than 126: round-off, not bit for bit)
    first = solve_modes(system).first(10)
    assert first.count == 10
    assert np.abs(first.shapes - modes.shapes[:, :10]).max() <= \
        1e-13 * np.abs(modes.shapes).max()
    assert np.abs(first.project(R) - ref[:10]).max() <= 1e-13 * np.abs(ref).max()
