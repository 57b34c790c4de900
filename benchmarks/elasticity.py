"""Assembly of the gear blank's 3D elasticity stiffness (``contact.body``'s mesh of the
thesis pinion at 15 strips, 27-node hexahedra, 3 x 3 x 3 Gauss points): geardyn's
batched element products (``contact.elasticity.isotropic_stiffness``) against
scikit-fem's ``linear_elasticity`` form on the same basis, in the same process.

Prints each time, their ratio and the largest difference (round-off expected). Run:
``.venv/bin/python benchmarks/elasticity.py [--slices N]``.
"""

from __future__ import annotations

import argparse
import math
import time

from skfem import Basis, ElementHex2, ElementVector, asm
from skfem.models.elasticity import lame_parameters, linear_elasticity

from geardyn.contact.body import Blank, _blank_mesh
from geardyn.contact.elasticity import isotropic_stiffness
from geardyn.gears.geometry import THESIS_RACK, GearGeometry, normal_from_transverse


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slices", type=int, default=15)
    args = ap.parse_args()
    mn, an = normal_from_transverse(2e-3, math.radians(20.0), 0.0)
    g = GearGeometry(30, mn, an, 0.0, "spur", 0.015, 0.0, THESIS_RACK)
    bl = Blank(g.teeth, 0.0125, g.root_radius, g.face_width, 207e9, 0.292)
    mesh, _ = _blank_mesh(bl, 1, nz=args.slices, nr=3)
    basis = Basis(mesh, ElementVector(ElementHex2()), intorder=5)
    t = time.perf_counter()
    K = isotropic_stiffness(basis, bl.E, bl.nu)
    t_ours = time.perf_counter() - t
    t = time.perf_counter()
    ref = asm(linear_elasticity(*lame_parameters(bl.E, bl.nu)), basis)
    t_skfem = time.perf_counter() - t
    diff = abs(K - ref).max() / abs(ref).max()
    print(f"{mesh.t.shape[1]} elements, {basis.N} DOFs")
    print(f"skfem linear_elasticity {t_skfem:8.2f} s")
    print(f"isotropic_stiffness     {t_ours:8.2f} s   ratio {t_skfem / t_ours:5.1f}x faster, "
          f"max |difference| {diff:.1e} of the largest entry")


if __name__ == "__main__":
    main()
