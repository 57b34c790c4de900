"""A diagonal spring-damper from one node to the housing or to a second node: the shape
shared by bearings and shaft couplings.

Stiffness k and damping c are diagonal over x, y, z, theta_x, theta_y, theta_z. Between
nodes a and b the element is the two-node block [[k, -k], [-k, k]] on (q_a, q_b); its
force is k (q_a - q_b) + c (q_a' - q_b'), the force that the part at node a exerts on the
link (q_b = 0 for a link to the housing).
"""

from __future__ import annotations

import functools

import numpy as np

from ...conventions import COMPONENTS, NDOF_NODE
from .base import ElementBase, Output, OutputKey, batch

FORCE_UNITS = ("N", "N", "N", "N m", "N m", "N m")


def two_node(d: np.ndarray) -> np.ndarray:
    """12x12 block [[d, -d], [-d, d]] of a spring (or damper) d (6x6) between two nodes.

    >>> two_node(np.eye(6))[0, [0, 6]].tolist()
    [1.0, -1.0]
    """
    return np.block([[d, -d], [-d, d]])


class DiagonalLink(ElementBase):
    """A link of kind ``kind`` ('bearing', 'coupling') called ``label`` from global node
    ``a`` to node ``b`` (None: the housing), with 6x6 diagonal stiffness ``k`` and
    damping ``c`` (None: none). Its outputs are the forces (x, y, z) and moments
    (theta_x, theta_y, theta_z) it carries, keyed ``KIND:LABEL:COMPONENT``."""

    def __init__(self, kind: str, label: str, a: int, b: int | None, k: np.ndarray,
                 c: np.ndarray | None):
        self.name = f"{kind}:{label}"
        self.kind, self.label = kind, label
        self.a, self.b = a, b
        dofs = np.arange(NDOF_NODE * a, NDOF_NODE * a + NDOF_NODE)
        if b is not None:
            dofs = np.concatenate([dofs, np.arange(NDOF_NODE * b, NDOF_NODE * b + NDOF_NODE)])
        self._dofs = dofs[None, :]
        self.k = k
        self.c = c

    def _block(self, d: np.ndarray | None) -> np.ndarray | None:
        if d is None:
            return None
        return batch(d if self.b is None else two_node(d))

    def K(self) -> np.ndarray | None:  # noqa: N802
        return self._block(self.k)

    def C(self) -> np.ndarray | None:  # noqa: N802
        return self._block(self.c)

    def outputs(self) -> list[Output]:
        dofs = self._dofs[0].reshape(-1, NDOF_NODE).T  # (component, node)
        rows_k = self._rows(self.k)
        rows_c = None if self.c is None else self._rows(self.c)
        return [Output(key, dofs[i], rows_k[i], FORCE_UNITS[i],
                       None if rows_c is None else rows_c[i])
                for i, key in enumerate(_output_keys(self.kind, self.label))]

    def _rows(self, d: np.ndarray) -> np.ndarray:
        """(component, node) coefficients of the force d (q_a - q_b) on the nodes' DOFs."""
        diag = np.diagonal(d)
        return diag[:, None] if self.b is None else np.stack([diag, -diag], axis=1)


@functools.lru_cache(maxsize=1024)
def _output_keys(kind: str, label: str) -> tuple[OutputKey, ...]:
    """The keys of a link's six outputs (immutable; the same for every build)."""
    return tuple(OutputKey(kind, label, comp) for comp in COMPONENTS)


def diagonal(values: tuple[float, ...] | None) -> np.ndarray | None:
    """diag(values) as floats, or None when there are none or all are zero."""
    if values is None or not any(values):
        return None
    return np.diag(np.asarray(values, dtype=float))
