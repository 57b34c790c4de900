"""The stiffness matrix of isotropic linear elasticity on a scikit-fem vector basis,
assembled element by element with batched matrix products.

skfem's own ``linear_elasticity`` form gives the same matrix (tested to round-off) but
evaluates its kernel once per pair of local basis functions in Python: 6561 calls on a
27-node hexahedron, about 20 s for a gear blank's 15-strip mesh. Here the element
matrices come from one product of the scalar shape-function gradients per chunk of
elements, 1.6 s (``benchmarks/elasticity.py`` prints both); the blank FE
(``contact.body``) and the plane compliance (``contact.compliance``) use it.

Weak form of Hooke's law for an isotropic solid (Timoshenko & Goodier 1970, ch. 1;
docs/references.md): a(u, v) = int lam div u div v + 2 mu eps(u):eps(v),
which for u = N_a e_i, v = N_b e_j is

    lam dN_a/dx_i dN_b/dx_j + mu (delta_ij grad N_a . grad N_b + dN_a/dx_j dN_b/dx_i).

In 2D this is plane strain (as skfem's form).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def lame(E: float, nu: float) -> tuple[float, float]:
    """Lame's lambda and mu (Pa) from Young's modulus ``E`` (Pa) and Poisson's ratio.

    >>> lam, mu = lame(210e9, 0.3)
    >>> round(lam / 1e9, 3), round(mu / 1e9, 3)
    (121.154, 80.769)
    """
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def isotropic_stiffness(basis, E: float, nu: float, chunk: int = 512) -> sp.csr_matrix:
    """K (N/m per unit thickness in 2D, N/m in 3D) of isotropic linear elasticity on the
    skfem ``basis`` of ``ElementVector(scalar element)`` (its quadrature and elements),
    Young's modulus ``E`` (Pa), Poisson's ratio ``nu``. Elements are taken ``chunk`` at
    a time (memory: chunk x (dim n)^2 doubles for n scalar shape functions).

    >>> from skfem import Basis, ElementHex1, ElementVector, MeshHex
    >>> b = Basis(MeshHex().refined(1), ElementVector(ElementHex1()))
    >>> K = isotropic_stiffness(b, 1.0, 0.25)
    >>> bool(abs(K - K.T).max() < 1e-15) and K.shape == (b.N, b.N)
    True
    """
    dim = basis.mesh.dim()
    n = basis.Nbfun // dim  # scalar shape functions; local vector index k = dim a + i
    # gradients of the scalar functions: component 0 of vector function dim * a
    grads = np.stack([basis.basis[dim * a][0].grad[0] for a in range(n)])  # (n, dim, e, q)
    dx = basis.dx  # (e, q): quadrature weight times the Jacobian
    lam, mu = lame(E, nu)
    eye = np.eye(dim)
    n_el = dx.shape[0]
    blocks = []
    for s in range(0, n_el, chunk):
        g = grads[:, :, s:s + chunk]  # (n, dim, c, q)
        X = np.ascontiguousarray(g.transpose(2, 0, 1, 3)).reshape(g.shape[2], n * dim, -1)
        # K1[e, (a, i), (b, j)] = int dN_a/dx_i dN_b/dx_j
        K1 = (X * dx[s:s + chunk, None, :]) @ X.transpose(0, 2, 1)
        K1 = K1.reshape(-1, n, dim, n, dim)
        dot = np.einsum("eakbk->eab", K1)  # grad N_a . grad N_b
        Ke = (lam * K1 + mu * K1.transpose(0, 1, 4, 3, 2)
              + mu * dot[:, :, None, :, None] * eye[None, None, :, None, :])
        blocks.append(Ke.reshape(-1, n * dim, n * dim))
    Ke = np.concatenate(blocks)  # (e, n dim, n dim), local order dim a + i = skfem's
    dofs = basis.element_dofs  # (n dim, e)
    rows = np.broadcast_to(dofs.T[:, :, None], Ke.shape).ravel()
    cols = np.broadcast_to(dofs.T[:, None, :], Ke.shape).ravel()
    return sp.coo_matrix((Ke.ravel(), (rows, cols)), shape=(basis.N, basis.N)).tocsr()
