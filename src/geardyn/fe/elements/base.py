"""The element protocol and the typed outputs an element can report.

An element (or a batch of like elements, as the beams of one shaft) knows the global
DOFs it couples and returns its matrices as dense blocks, batched as (e, n, n) for e
elements of n DOFs each:

- ``K()``: stiffness (N/m, N, N m/rad),
- ``M()``: mass (kg, kg m, kg m^2),
- ``C()``: viscous damping (N s/m, ...), or None,
- ``G()``: gyroscopic matrix per rad/s of the element's own shaft spin, or None; the
  equations of motion are M q'' + (C + Omega_e G_e) q' + K q = f with Omega_e the spin of
  the element's shaft (rad/s, positive counter-clockwise about +z),
- ``spin``: the element's shaft speed per unit input-shaft speed, signed (+ counter-
  clockwise), from the train ratios, so that the assembled G is per rad/s of the input.

``outputs()`` lists what the element can report as linear functionals of the DOFs
(``Output``: y = row_k . X + i w row_c . X), each identified by an ``OutputKey``.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, overload, runtime_checkable

import numpy as np


class OutputKey(NamedTuple):
    """What an output is: ``kind`` ('dte', 'loa', 'mesh_force', 'bearing', 'coupling', 'dof'),
    ``element`` (mesh, bearing, coupling or DOF name) and ``component`` ('x', 'y', 'z', 'theta_x',
    ... for bearings; '' otherwise). ``str()`` gives the stable text form used in files,
    e.g. 'dte:m12', 'bearing:b6:x', 'dof:g1:theta_z'. Immutable, hashable and ordered by
    (kind, element, component); a named tuple, since a forced response makes dozens per
    variant (a frozen dataclass takes twice as long to make)."""

    kind: str
    element: str
    component: str = ""

    def __str__(self) -> str:
        return f"{self.kind}:{self.element}" + (f":{self.component}" if self.component else "")

    @classmethod
    def parse(cls, text: str) -> OutputKey:
        """The key of a text form written by ``str()``.

        >>> OutputKey.parse("bearing:b6:x")
        OutputKey(kind='bearing', element='b6', component='x')
        >>> str(OutputKey.parse("dof:g1:theta_z"))
        'dof:g1:theta_z'
        """
        kind, _, rest = text.partition(":")
        if kind in ("bearing", "coupling"):
            element, _, comp = rest.rpartition(":")
            return cls(kind, element, comp)
        return cls(kind, rest)


class Output(NamedTuple):
    """A linear output y = row_k X + i w row_c X over the element's ``dofs`` (global
    indices): the spring part and, where the element has damping, the damper part (w the
    excitation's circular frequency). Unit: ``unit`` ('m', 'N', 'N m', 'rad')."""

    key: OutputKey
    dofs: np.ndarray
    row_k: np.ndarray
    unit: str
    row_c: np.ndarray | None = None


@runtime_checkable
class Element(Protocol):
    """What the assembler needs of an element (see the module docstring)."""

    name: str  # owner of its strain energy: 'shaft:input', 'bearing:b6', 'mesh:m12', ...
    spin: float

    def dofs(self) -> np.ndarray: ...  # (e, n) global DOF indices

    def K(self) -> np.ndarray | None: ...  # noqa: N802 - the textbook symbols

    def M(self) -> np.ndarray | None: ...  # noqa: N802

    def C(self) -> np.ndarray | None: ...  # noqa: N802

    def G(self) -> np.ndarray | None: ...  # noqa: N802

    def outputs(self) -> list[Output]: ...


class ElementBase:
    """Defaults for the optional parts of the protocol: no mass, damping, spin or
    outputs. Subclasses set ``name`` and ``_dofs`` and override what they have."""

    name: str = ""
    spin: float = 0.0
    _dofs: np.ndarray

    def dofs(self) -> np.ndarray:
        return self._dofs

    def K(self) -> np.ndarray | None:  # noqa: N802
        return None

    def M(self) -> np.ndarray | None:  # noqa: N802
        return None

    def C(self) -> np.ndarray | None:  # noqa: N802
        return None

    def G(self) -> np.ndarray | None:  # noqa: N802
        return None

    def outputs(self) -> list[Output]:
        return []


@overload
def batch(block: np.ndarray) -> np.ndarray: ...
@overload
def batch(block: None) -> None: ...
@overload
def batch(block: np.ndarray | None) -> np.ndarray | None: ...
def batch(block: np.ndarray | None) -> np.ndarray | None:
    """A single (n, n) block as a batch of one, (1, n, n); None stays None."""
    return None if block is None else np.asarray(block, dtype=float)[None, :, :]
