"""``contact.elasticity.isotropic_stiffness`` against scikit-fem's own
``linear_elasticity`` form (independent code: the same weak form evaluated pair by pair
of basis functions) on distorted meshes of the two elements geardyn uses: 27-node
hexahedra (the gear blank, 3 x 3 x 3 Gauss points) and 9-node quadrilaterals (the plane
compliance, plane strain). Tolerance 1e-13 of the largest entry: both are sums of the
same products in a different order, so they agree to round-off."""

from __future__ import annotations

import numpy as np
import pytest
from skfem import Basis, ElementHex2, ElementQuad2, ElementVector, MeshHex, MeshQuad, asm
from skfem.models.elasticity import lame_parameters, linear_elasticity

from geardyn.contact.elasticity import isotropic_stiffness, lame


@pytest.mark.parametrize("mesh, elem, intorder", [
    (MeshHex().refined(1), ElementHex2(), 5),
    (MeshQuad().refined(2), ElementQuad2(), 4),
])
def test_same_matrix_as_scikit_fem(mesh, elem, intorder):
    mesh = type(mesh)(mesh.p + 0.1 * np.sin(3 * mesh.p[::-1]), mesh.t)  # curved cells
    basis = Basis(mesh, ElementVector(elem), intorder=intorder)
    ref = asm(linear_elasticity(*lame_parameters(2.07e11, 0.292)), basis)
    K = isotropic_stiffness(basis, 2.07e11, 0.292, chunk=3)  # several chunks
    assert abs(K - ref).max() < 1e-13 * abs(ref).max()


def test_subset_of_elements_keeps_the_global_numbering():
    """A basis on some elements (the plane compliance's body annulus at its own modulus)
    assembles into the full DOF numbering: the two halves add up to the whole."""
    mesh = MeshQuad().refined(2)
    e = ElementVector(ElementQuad2())
    cells = np.arange(mesh.t.shape[1])
    whole = isotropic_stiffness(Basis(mesh, e, intorder=4), 1.0, 0.3)
    parts = sum(isotropic_stiffness(Basis(mesh, e, intorder=4, elements=c), 1.0, 0.3)
                for c in (cells[:5], cells[5:]))
    assert abs(whole - parts).max() < 1e-14 * abs(whole).max()


def test_lame_parameters_match_scikit_fem():
    np.testing.assert_allclose(lame(2.07e11, 0.292), lame_parameters(2.07e11, 0.292),
                               rtol=1e-15)
