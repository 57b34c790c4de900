"""DOF map and sparse assembly. Knows no physics: names in, indices out; blocks scattered.

``assemble(elements, n_dof)`` loops over elements that follow ``fe.elements.Element`` and
sums their K, M, C and spin-weighted G into sparse matrices; it never looks at what an
element is.

Every DOF has a name a user can type: ``SHAFT:NODE:COMPONENT`` (node 1-based along the
shaft, e.g. ``input:3:theta_z``) or ``GEAR:COMPONENT`` (e.g. ``g1:theta_z``), with the
components of ``geardyn.conventions.COMPONENTS``.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from ..conventions import COMPONENTS, NDOF_NODE


class Node(NamedTuple):
    """A global node: its shaft, its 1-based index along the shaft and its global position
    (m). Immutable (a named tuple: a build makes one per node)."""

    shaft: str
    index: int  # type: ignore[assignment]  # 1-based along the shaft (shadows tuple.index)
    xyz: tuple[float, float, float]  # global position, m


@dataclass
class DofMap:
    """Global nodes, six DOFs each, in node order; aliases map gear names to nodes."""

    nodes: list[Node] = field(default_factory=list)
    aliases: dict[str, int] = field(default_factory=dict)  # gear name -> global node
    _lookup: dict[tuple[str, int], int] = field(default_factory=dict)

    def add_node(self, shaft: str, index: int, xyz: tuple[float, float, float]) -> int:
        self.nodes.append(Node(shaft, index, xyz))
        self._lookup[(shaft, index)] = len(self.nodes) - 1
        return len(self.nodes) - 1

    @property
    def n_dof(self) -> int:
        return NDOF_NODE * len(self.nodes)

    def node(self, shaft: str, index: int) -> int:
        return self._lookup[(shaft, index)]

    def node_dofs(self, node: int) -> np.ndarray:
        """The six global DOF indices of global node ``node``."""
        return np.arange(NDOF_NODE * node, NDOF_NODE * node + NDOF_NODE)

    def names(self) -> list[str]:
        """Canonical name of every DOF, in DOF order."""
        return [f"{n.shaft}:{n.index}:{c}" for n in self.nodes for c in COMPONENTS]

    def shaft_of_dof(self) -> np.ndarray:
        return np.repeat(np.array([n.shaft for n in self.nodes], dtype=object), NDOF_NODE)

    def component_of_dof(self) -> np.ndarray:
        return np.tile(np.arange(NDOF_NODE), len(self.nodes))

    def index(self, name: str) -> int:
        """Global index of a named DOF; KeyError with the closest valid names."""
        parts = name.split(":")
        comp = parts[-1]
        try:
            if comp not in COMPONENTS:
                raise KeyError
            if len(parts) == 2:
                node = self.aliases[parts[0]]
            elif len(parts) == 3:
                node = self._lookup[(parts[0], int(parts[1]))]
            else:
                raise KeyError
        except (KeyError, ValueError):
            pool = self.names() + [f"{g}:{c}" for g in self.aliases for c in COMPONENTS]
            close = difflib.get_close_matches(name, pool, n=3)
            hint = f"; closest: {', '.join(close)}" if close else ""
            raise KeyError(
                f"no DOF named {name!r}: expected SHAFT:NODE:COMPONENT or GEAR:COMPONENT "
                f"with COMPONENT one of {', '.join(COMPONENTS)}{hint}"
            ) from None
        return NDOF_NODE * node + COMPONENTS.index(comp)


def scatter_indices(dofs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row and column of every entry of e dense (n, n) blocks at ``dofs`` (e, n), in the
    blocks' C order: entry (a, i, j) goes to (dofs[a, i], dofs[a, j]).

    >>> [r.tolist() for r in scatter_indices(np.array([[4, 7]]))]
    [[4, 4, 7, 7], [4, 7, 4, 7]]
    """
    dofs = np.asarray(dofs)
    e, n = dofs.shape
    rows = dofs[:, :, None].repeat(n, axis=2).ravel()
    cols = dofs[:, None, :].repeat(n, axis=1).ravel()
    return rows, cols


@dataclass(frozen=True)
class Pattern:
    """Where the scattered entries of a set of element blocks go in CSR form: ``order``
    sorts the entries by (row, column), stably, so that duplicates keep the elements'
    order; ``first`` is where each (row, column) group starts in that order; ``indices``
    and ``indptr`` are the CSR structure of the groups. It depends only on the DOFs, not
    on the values, so builds with the same topology (a study's variants) share it."""

    order: np.ndarray
    first: np.ndarray
    rows: np.ndarray  # row of each group
    indices: np.ndarray
    indptr: np.ndarray

    @classmethod
    def of(cls, rows: np.ndarray, cols: np.ndarray, n: int) -> Pattern:
        key = rows.astype(np.int64) * n + cols
        order = np.argsort(key, kind="stable")
        k = key[order]
        first = np.flatnonzero(np.concatenate([[True], k[1:] != k[:-1]]))
        uk = k[first]
        r = uk // n
        indptr = np.concatenate([[0], np.cumsum(np.bincount(r, minlength=n))])
        return cls(order, first, r, (uk % n).astype(np.int32), indptr.astype(np.int32))

    def csr(self, vals: np.ndarray, n: int, like: tuple[np.ndarray, sp.csr_matrix] | None = None
            ) -> tuple[sp.csr_matrix, np.ndarray]:
        """The n x n CSR matrix of the entries ``vals`` (in scatter order): each entry's
        duplicates summed left to right in the elements' order, explicit zeros dropped;
        with the mask of its nonzero groups. ``like``: the (mask, matrix) of an earlier
        call on this pattern, whose structure is used again where the masks are equal
        (the zeros of a structure are those of its element blocks, mostly the same from
        one variant to the next)."""
        data = np.add.reduceat(vals[self.order], self.first) if vals.size else vals
        indices, indptr = self.indices, self.indptr
        nz = data != 0.0
        if not nz.all():
            if like is not None and np.array_equal(like[0], nz):
                indices, indptr = like[1].indices, like[1].indptr
            else:
                indices = indices[nz]
                counts = np.bincount(self.rows[nz], minlength=n)
                indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
            data = data[nz]
        return sp.csr_matrix((data, indices, indptr), shape=(n, n)), nz


class Assembler:
    """Accumulates dense element blocks into a sparse n x n matrix (summed once, through
    the ``Pattern`` of their DOFs)."""

    def __init__(self, n: int):
        self.n = n
        self._dofs: list[np.ndarray] = []
        self._vals: list[np.ndarray] = []

    def add(self, dofs: np.ndarray, block: np.ndarray) -> None:
        """Add one dense block at ``dofs`` (len n, block n x n)."""
        self.add_many(np.asarray(dofs)[None, :], np.asarray(block)[None, :, :])

    def add_many(self, dofs: np.ndarray, blocks: np.ndarray) -> None:
        """Add e blocks at once: ``dofs`` (e, n) global DOF indices, ``blocks`` (e, n, n)."""
        self._dofs.append(np.asarray(dofs))
        self._vals.append(np.asarray(blocks, dtype=float).ravel())

    def tocsr(self, patterns: dict[tuple, Pattern] | None = None,
              matrices: dict[tuple, tuple[np.ndarray, sp.csr_matrix, np.ndarray]] | None = None
              ) -> sp.csr_matrix:
        """The summed CSR matrix. ``patterns``: a dict of ``Pattern`` by topology (the
        DOF arrays of the blocks, in order) to take the pattern from and add it to
        (``ElementCache.patterns``), or None. ``matrices``: the last matrix made of each
        topology with its entries (``ElementCache.matrices``): entries equal to those, bit
        for bit, give that very matrix (a study's mass matrix, the same in every
        variant), others its structure where their zeros are the same; assembled matrices
        are never modified."""
        if not self._dofs:
            return sp.csr_matrix((self.n, self.n))
        vals = np.concatenate(self._vals)
        if patterns is None:
            return self._pattern().csr(vals, self.n)[0]
        key = (self.n, *((d.shape, d.tobytes()) for d in self._dofs))
        like = None
        if matrices is not None and key in matrices:
            last, matrix, mask = matrices[key]
            if np.array_equal(last, vals):  # (a NaN never equals: assembled afresh)
                return matrix
            like = (mask, matrix)
        pattern = patterns.get(key)
        if pattern is None:
            pattern = patterns[key] = self._pattern()
        out, mask = pattern.csr(vals, self.n, like)
        if matrices is not None:
            matrices[key] = (vals, out, mask)
        return out

    def _pattern(self) -> Pattern:
        at = [scatter_indices(d) for d in self._dofs]
        return Pattern.of(np.concatenate([r for r, _ in at]),
                          np.concatenate([c for _, c in at]), self.n)


@dataclass
class Matrices:
    """Assembled sparse K, M, C (None: no element has damping) and G (per rad/s of the
    input shaft: the sum of each element's G times its ``spin``; None: no gyroscopic
    terms)."""

    K: sp.csr_matrix
    M: sp.csr_matrix
    C: sp.csr_matrix | None
    G: sp.csr_matrix | None


def assemble(elements, n_dof: int, which: str = "KMCG",
             cache: ElementCache | None = None) -> Matrices:
    """Scatter every element's blocks into n_dof x n_dof sparse matrices (those named in
    ``which``; the others are None). ``cache``: an ``ElementCache`` whose CSR patterns
    (by topology) are used and extended; the matrices are the same, bit for bit, with or
    without it."""
    acc = {k: Assembler(n_dof) for k in "KMCG"}
    used = dict.fromkeys("KMCG", False)
    for el in elements:
        for key in which:
            blocks = getattr(el, key)()
            if blocks is None:
                continue
            if key == "G":
                if el.spin == 0.0:
                    continue
                blocks = el.spin * blocks
            acc[key].add_many(el.dofs(), blocks)
            used[key] = True

    def done(key: str) -> sp.csr_matrix | None:
        if not used[key]:
            return None
        if cache is None:
            return acc[key].tocsr()
        return acc[key].tocsr(cache.patterns, cache.matrices)

    return Matrices(done("K"), done("M"), done("C"), done("G"))


def _hashable(v):
    """A hashable stand-in for an element constructor argument (arrays by shape, type
    and bytes; lists and tuples element-wise)."""
    t = type(v)
    if t is float or t is int or t is str or v is None:
        return v
    if t is np.ndarray:
        return (v.shape, v.dtype.str, v.tobytes())
    if t is tuple:
        try:
            hash(v)  # a tuple of numbers (a bearing's six stiffnesses): itself
            return v
        except TypeError:
            return (t, *map(_hashable, v))
    if t is list:
        return (t, *map(_hashable, v))
    return v


class ElementCache:
    """Elements shared by the builds of a study's variants. Explicit: a build uses it only
    when given one (``geardyn.fe.system.build_system(gb, cache=...)``).

    Key: an element's class and every argument of its constructor. An element is a pure
    function of them and never changes after construction, so equal arguments give an
    equal element, matrices included (arrays compare by shape, type and bytes). Every
    build gathers the entries of all its elements afresh, in its own order, so its K, M
    and C are bit for bit those of a build without the cache (summing a shared part
    first would change the last bits, which this ill-conditioned problem amplifies to
    1e-11 in the benchmark's bearing forces); when those entries equal, bit for bit, the
    last ones of the same topology (a study's mass matrix), the build gets that same
    matrix object, which nothing modifies.

    Lifetime: its owner's. ``geardyn.studies.evaluate.evaluate_batch`` makes one per
    task (at most 32 variants) and drops it afterwards: nothing outlives the task. Not
    thread-safe.
    """

    def __init__(self) -> None:
        self._elements: dict = {}
        self.patterns: dict = {}  # CSR patterns by topology (``Assembler.tocsr``)
        # the last matrix of each topology, with its entries and the mask of its nonzeros
        self.matrices: dict = {}
        self.rigid_modes: dict = {}  # rigid-body mode counts by topology
        self.shaft_nodes: dict = {}  # node coordinates of a shaft by its sections and parts
        self.shafts: dict = {}  # a shaft's beam elements by their inputs (fe.system)
        self.hits = 0  # elements taken from the cache (for tests and profiles)

    def copy(self) -> ElementCache:
        """A new cache holding what this one holds (the same immutable elements, patterns
        and matrices), whose additions stay its own."""
        out = ElementCache()
        for name, held in vars(self).items():
            if isinstance(held, dict):  # every store of the cache (the hit count starts at 0)
                setattr(out, name, dict(held))
        return out

    def element(self, cls, *args):
        """``cls(*args)``, or the equal element made earlier."""
        key = (cls, *map(_hashable, args))
        el = self._elements.get(key)
        if el is None:
            el = self._elements[key] = cls(*args)
        else:
            self.hits += 1
        return el
