"""The element protocol: bearings between two shafts, element damping, the assembler.

References:
- Parallel beams joined at every node by rigid links bend, stretch and twist as one beam
  whose EA, EI, GJ, mass and rotary inertia are the sums (the section properties of a
  composite section of one material add, Timoshenko & Gere). A solid shaft of diameter
  d inside a tube (d, D) is then the solid shaft D. In the FE model this is exact for
  Euler-Bernoulli elements (element matrices linear in EA, EI, GJ, rho A, rho I), so the
  test takes the shear-free limit (A/A_s = 1e-12): Timoshenko elements of the two parts
  have different shear parameters (I/A differs) and their sum is not one Timoshenko
  element (0.2-3 % apart at 6 elements, a discretisation difference). With links of
  stiffness k the frequencies converge as 1/k (a penalty; see STIFF).
- Static equilibrium of every free body (exact for a linear FE model; round-off sets
  the tolerance).
- Energy balance of a steady harmonic state: the power the loads put in equals the
  power the dampers take out (exact; round-off).
"""

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from geardyn.deck import parse_deck, to_gearbox
from geardyn.dynamics.modal import solve_modes
from geardyn.fe.elements import BearingElement, Element, MeshElement
from geardyn.fe.system import build_system

# N/m, N m/rad: the rigid links. The largest beam element stiffness is EA/l ~ 5e9 N/m;
# the penalty error falls as 1/k (measured: 1.3e-4 at 1e12, 1.3e-5 at 1e13) until
# round-off (eps k / k_housing) takes over above ~1e14, so 1e13 is the sweet spot.
STIFF = 1e13


def _deck(shafts, bearings, shear=1e-12):
    return {
        "name": "coaxial", "model": {"shear_constant": shear},
        "materials": {"steel": {"youngs_modulus": 2.07e11, "poisson_ratio": 0.3,
                                "density": 7850.0}},
        "shafts": shafts, "bearings": bearings,
        "operation": {"input_shaft": "inner", "torque": 0.0},
    }


def _ground(shaft, node):
    return {"shaft": shaft, "node": node, "kx": 2e8, "ky": 3e8, "kz": 1e8,
            "k_theta_x": 1e5, "k_theta_y": 1e5, "k_theta_z": 1e4}


def _coupled(n=6, L=0.3, d=0.02, D=0.04):
    sec = lambda do, di: [{"length": L, "outer_diameter": do, "inner_diameter": di,  # noqa: E731
                           "elements": n}]
    shafts = {"inner": {"material": "steel", "sections": sec(d, 0.0)},
              "outer": {"material": "steel", "sections": sec(D, d), "position": [0.0, 0.0]}}
    bearings = {"g1": _ground("outer", 1), "g2": _ground("outer", n + 1)}
    for i in range(1, n + 2):
        bearings[f"n{i}"] = {"shaft": "inner", "node": i, "outer": "outer", "outer_node": i,
                             **{k: STIFF for k in ("kx", "ky", "kz", "k_theta_x",
                                                   "k_theta_y", "k_theta_z")}}
    return _deck(shafts, bearings)


def _single(n=6, L=0.3, D=0.04):
    shafts = {"inner": {"material": "steel", "sections": [
        {"length": L, "outer_diameter": D, "inner_diameter": 0.0, "elements": n}]}}
    return _deck(shafts, {"g1": _ground("inner", 1), "g2": _ground("inner", n + 1)})


def _build(raw):
    return build_system(to_gearbox(parse_deck(raw)))


def test_every_element_follows_the_protocol():
    s = _build(_coupled())
    assert s.elements and all(isinstance(e, Element) for e in s.elements)
    assert {type(e) for e in s.elements} >= {BearingElement}


def test_shaft_in_a_tube_joined_rigidly_is_one_solid_shaft():
    """Inner solid shaft d = 20 mm inside a tube 40/20 mm, joined at every node in all six
    DOFs: the natural frequencies equal those of one solid 40 mm shaft (see module doc;
    the penalty error at 1e13 N/m is ~1.3e-5 on the highest modes, 4e-7 on the lowest)."""
    fc = solve_modes(_build(_coupled())).frequencies_hz
    fs = solve_modes(_build(_single())).frequencies_hz
    n = fs.size
    # the coupled model has the single model's modes plus the links' own (very high) ones
    np.testing.assert_allclose(fc[:n], fs, rtol=3e-5)
    np.testing.assert_allclose(fc[:3], fs[:3], rtol=1e-6)
    assert fc[n] > 10 * fs[-1]


def test_bearing_between_shafts_transmits_the_load_and_balances():
    """A radial force on the inner shaft, supported only through the bearings between the
    shafts: each free body is in equilibrium, so the bearings between the shafts carry
    the whole force (from their own relative displacement) and the housing bearings react
    it. Loose links (1e7 N/m) so the relative displacement is well above round-off."""
    raw = _coupled()
    for b in raw["bearings"].values():
        if "outer" in b:
            b.update(kx=1e7, ky=1e7, kz=1e7, k_theta_x=1e4, k_theta_y=1e4, k_theta_z=1e4)
    s = _build(raw)
    f = np.zeros(s.n_dof)
    F = 1000.0
    f[s.dofmap.index("inner:3:x")] = F
    u = sla.spsolve(s.K.tocsc(), f)

    def force(name, comp):
        o = next(o for o in s.bearings[name].outputs() if o.key.component == comp)
        return float(o.row_k @ u[o.dofs])

    links = [n for n, b in s.bearings.items() if b.outer is not None]
    ground = [n for n, b in s.bearings.items() if b.outer is None]
    assert sum(force(n, "x") for n in links) == pytest.approx(F, rel=1e-9)
    assert sum(force(n, "x") for n in ground) == pytest.approx(F, rel=1e-9)
    assert abs(sum(force(n, "y") for n in links + ground)) < 1e-9 * F
    # moment balance of the inner shaft about y at its start (an x-force F at z has the
    # moment z F): the links' forces and moments carry the applied force's moment
    z = {n: s.dofmap.nodes[s.bearings[n].inner].xyz[2] for n in links}
    z_load = s.dofmap.nodes[s.dofmap.index("inner:3:x") // 6].xyz[2]
    m_links = sum(z[n] * force(n, "x") + force(n, "theta_y") for n in links)
    assert m_links == pytest.approx(z_load * F, rel=1e-8)


def test_bearing_between_shafts_needs_coaxial_nodes():
    raw = _coupled()
    raw["shafts"]["outer"]["position"] = [0.001, 0.0]
    from geardyn.model.gearbox import ModelError

    with pytest.raises(ModelError, match="coaxial"):
        _build(raw)


def test_grounded_bearing_force_rows_are_the_old_k_times_x():
    """A grounded bearing's force is k x (thesis eq 3.5.1): row_k = diag(k)."""
    b = BearingElement("b", 2, None, (1.0, 2.0, 3.0, 4.0, 5.0, 6.0), scale=10.0)
    rows = [o.row_k[0] for o in b.outputs()]
    assert rows == [10.0, 20.0, 30.0, 40.0, 50.0, 60.0]
    assert b.C() is None


def test_mesh_element_owns_its_force_vector():
    h = np.arange(12.0)
    m = MeshElement("m", ("a", "b"), (0, 1), h, 2.0, (0.1, 0.2), damping=3.0)
    dofs, v = m.force_vector(1e-6)
    np.testing.assert_array_equal(dofs, np.arange(12))
    np.testing.assert_allclose(v, 2e-6 * h)
    np.testing.assert_allclose(m.C()[0], 3.0 * np.outer(h, h))


def test_assembler_reuses_a_structure_only_where_the_zeros_are_the_same():
    """A cached topology whose entries change (a study's next variant) keeps the earlier
    matrix's structure only when its zeros fall in the same places; entries that become
    zero, or stop being zero, give the structure of a fresh assembly (compared with an
    assembly without any cache: the same indices and values, bit for bit)."""
    from geardyn.fe.assemble import Assembler, ElementCache

    dofs = np.array([[0, 1, 2], [2, 3, 4]])
    base = np.arange(1.0, 19.0).reshape(2, 3, 3)
    cache = ElementCache()
    variants = [base, base * 2.0]  # no zeros
    for scale, zero in [(3.0, (0, 0, 1)), (4.0, (0, 0, 1)), (5.0, (1, 2, 0)), (6.0, (0, 0, 1))]:
        b = base * scale  # a zero that stays, moves, then comes back
        b[zero] = 0.0
        variants.append(b)
    seen = []
    for blocks in variants:
        cached, fresh = Assembler(5), Assembler(5)
        cached.add_many(dofs, blocks)
        fresh.add_many(dofs, blocks)
        a = cached.tocsr(cache.patterns, cache.matrices)
        b = fresh.tocsr()
        assert np.array_equal(a.indptr, b.indptr) and np.array_equal(a.indices, b.indices)
        assert np.array_equal(a.data, b.data)
        assert np.array_equal(a.toarray(), blocks_sum(dofs, blocks))
        seen.append(a)
    assert np.shares_memory(seen[3].indices, seen[2].indices)  # the same zeros: reused
    assert not np.shares_memory(seen[4].indices, seen[3].indices)
    assert seen[2].nnz == seen[0].nnz - 1


def blocks_sum(dofs, blocks):
    """The dense sum of the blocks at their DOFs (a plain loop: the reference)."""
    out = np.zeros((5, 5))
    for d, b in zip(dofs, blocks, strict=True):
        out[np.ix_(d, d)] += b
    return out
