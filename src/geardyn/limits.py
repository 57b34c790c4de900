"""Limits on deck values, in one table: what is possible and what is usual.

Every quantity of a deck is checked here after the schema has read it (in SI):

- outside its **possible** range (``hard``) the deck is refused (DeckError naming the
  field, the value and the range): such values overflow or underflow in the model
  (density 1e308, a diameter of 1e-300 m) and would reach the solvers as inf, nan or a
  division by zero;
- outside its **usual** range it is accepted with one warning (naming the field, the
  value and the usual range), since plain numbers are SI and ``face_width = 15`` is
  15 m, not 15 mm.

It also holds the memory limit: ``GEARDYN_MAX_MEMORY`` (bytes, or a quantity such as
``"8 GB"``; default 4 GB) bounds what a model, a speed sweep or a REXS file may take, so
that a deck that would need more is refused before anything is allocated.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Collection
from dataclasses import dataclass
from typing import Any

from .units import show


@dataclass(frozen=True)
class Range:
    """Possible (hard) and usual bounds of one deck quantity, in SI ``unit``."""

    unit: str
    hard: tuple[float, float]  # |value| outside (zero excepted): refused
    usual: tuple[float, float]  # |value| outside (zero excepted): a warning
    zero_ok: bool = True  # zero is checked by the schema, not here


# Field name (or "Class.field" where a name means different things) -> Range.
RANGES: dict[str, Range] = {
    "youngs_modulus": Range("Pa", (1e3, 1e24), (5e8, 1.2e12)),
    "shear_modulus": Range("Pa", (1e3, 1e24), (2e8, 5e11)),
    "density": Range("kg/m^3", (1e-30, 1e6), (500.0, 25e3)),
    "length": Range("m", (1e-12, 1e3), (1e-4, 20.0)),
    "outer_diameter": Range("m", (1e-9, 1e3), (1e-3, 5.0)),
    "inner_diameter": Range("m", (0.0, 1e3), (0.0, 5.0)),
    "z0": Range("m", (0.0, 1e4), (0.0, 50.0)),
    "ShaftDeck.position": Range("m", (0.0, 1e4), (0.0, 50.0)),
    "position": Range("m", (0.0, 1e3), (0.0, 20.0)),
    "module": Range("m", (1e-6, 1.0), (1e-4, 0.1)),
    "face_width": Range("m", (1e-6, 100.0), (1e-3, 1.0)),
    "bore_radius": Range("m", (0.0, 1e3), (0.0, 2.5)),
    "tip_relief": Range("m", (0.0, 0.1), (1e-7, 1e-3)),
    "root_relief": Range("m", (0.0, 0.1), (1e-7, 1e-3)),
    "crowning": Range("m", (0.0, 0.1), (1e-7, 1e-3)),
    "tip_relief_length": Range("m", (0.0, 10.0), (1e-5, 0.1)),
    "root_relief_length": Range("m", (0.0, 10.0), (1e-5, 0.1)),
    "MeshDeck.stiffness": Range("N/m", (1e-3, 1e20), (1e6, 5e10)),
    "kx": Range("N/m", (0.0, 1e20), (1e5, 1e11)),
    "ky": Range("N/m", (0.0, 1e20), (1e5, 1e11)),
    "kz": Range("N/m", (0.0, 1e20), (1e5, 1e11)),
    "k_theta_x": Range("N*m/rad", (0.0, 1e20), (1.0, 1e13)),
    "k_theta_y": Range("N*m/rad", (0.0, 1e20), (1.0, 1e13)),
    "k_theta_z": Range("N*m/rad", (0.0, 1e20), (1.0, 1e13)),
    "scale": Range("", (1e-12, 1e12), (1e-4, 1e4)),
    "torque": Range("N*m", (0.0, 1e40), (1e-2, 1e7)),
    "amplitude": Range("m", (0.0, 1.0), (1e-9, 1e-4)),
    "start": Range("rad/s", (1e-6, 1e7), (1e-2, 1e4)),
    "stop": Range("rad/s", (1e-6, 1e7), (1e-2, 1e4)),
    "RayleighDeck.alpha": Range("1/s", (0.0, 1e9), (1e-6, 1e4)),
    "RayleighDeck.beta": Range("s", (0.0, 1.0), (1e-12, 1e-2)),
    "alpha": Range("rad", (0.0, 1e3), (0.0, 7.0)),
    "gamma": Range("rad", (0.0, 1e3), (0.0, 7.0)),
    "phase": Range("rad", (0.0, 1e3), (0.0, 7.0)),
}

DEFAULT_MEMORY = 4 * 1024**3


def _lookup(cls: str, field: str) -> Range | None:
    return RANGES.get(f"{cls}.{field}") or RANGES.get(field)


_FIELD_RANGES: dict[type, list[tuple[str, Range | None]]] = {}


def _field_ranges(model: type) -> list[tuple[str, Range | None]]:
    """(field, its Range or None) of a deck model class, in field order: a pure function
    of the class and RANGES, worked out once per class."""
    out = _FIELD_RANGES.get(model)
    if out is None:
        out = _FIELD_RANGES[model] = [(name, _lookup(model.__name__, name))
                                      for name in model.model_fields]  # type: ignore[attr-defined]
    return out


def _raw_at(raw: Any, path: tuple) -> Any:
    for p in path:
        if isinstance(raw, dict) and p in raw:
            raw = raw[p]
        elif isinstance(raw, list | tuple) and isinstance(p, int) and 0 <= p < len(raw):
            raw = raw[p]
        else:
            return None
    return raw


def _fmt(x: float, unit: str) -> str:
    return f"{x:.6g} {unit}".strip()


def check_ranges(deck: Any, raw: dict | None = None,
                 only: Collection[str] | None = None,
                 paths: Collection[tuple[str, ...]] | None = None) -> list[str]:
    """Check every quantity of a parsed deck against RANGES (with ``only``: the
    quantities of those top-level tables, in the same order).

    Parameters
    ----------
    deck : geardyn.deck.Deck
        The deck as the schema read it (SI values).
    raw : dict, optional
        The deck dict it was read from, to tell plain numbers (SI) from strings with units
        in the warnings.
    only : collection of str, optional
        Top-level field names of the deck to check (a study variant's changed tables; the
        others passed already); None: all.
    paths : collection of tuple of str, optional
        Key paths (``*``: any key) below which to check, the rest skipped (the values a
        study variant sets; see ``geardyn.deck.parse_variant``); every quantity below a
        list is checked. None: no restriction. The checks keep their order.

    Returns
    -------
    list of str
        One warning per value outside its usual range (also issued as UserWarning).

    Raises
    ------
    ValueError
        ``(path, message)`` in ``args`` for the first value outside its possible range.
    """
    from pydantic import BaseModel

    found: list[str] = []

    def leaf(path: tuple, r: Range, x: Any) -> None:
        if isinstance(x, bool) or not isinstance(x, int | float):
            return
        a = abs(float(x))
        if not math.isfinite(a):
            where = ".".join(map(str, path))  # the path text only for a message
            raise ValueError(where, f"{where} = {x!r}: expected a finite value")
        if a == 0.0:
            return
        lo, hi = r.hard
        if not lo <= a <= hi:
            where = ".".join(map(str, path))
            raise ValueError(where, f"{where} = {_fmt(x, r.unit)}: expected a finite "
                             f"magnitude from {_fmt(lo, r.unit)} to {_fmt(hi, r.unit)} (outside it "
                             "the model overflows or loses all precision)")
        ulo, uhi = r.usual
        if not ulo <= a <= uhi:
            where = ".".join(map(str, path))
            given = _raw_at(raw, path) if raw is not None else None
            hint = ""
            if isinstance(given, int | float) and not isinstance(given, bool) and r.unit:
                hint = (f"; a plain number is SI ({r.unit}): write units, e.g. "
                        f"'{given:g} mm'" if r.unit == "m" else
                        f"; a plain number is SI ({r.unit})")
            elif isinstance(given, str):
                hint = f" (given as {show(given)})"
            found.append(f"{where} = {_fmt(x, r.unit)} is outside the usual range "
                         f"{_fmt(ulo, r.unit)} to {_fmt(uhi, r.unit)}{hint}")

    def walk(obj: Any, path: tuple, pats: list[tuple[str, ...]] | None) -> None:
        # pats: the remaining parts of the paths that reach obj, or None: check all below
        if isinstance(obj, BaseModel):
            fields = _field_ranges(type(obj))
            if pats is not None and all(p[0] != "*" for p in pats):
                heads = {p[0] for p in pats}
                fields = [(n, r) for n, r in fields if n in heads]  # in field order
            for name, r in fields:
                if only is not None and not path and name not in only:
                    continue
                sub = _below(pats, name)
                if sub == []:
                    continue
                v = getattr(obj, name)
                if isinstance(v, BaseModel | dict | list | tuple):
                    if isinstance(v, tuple) and all(isinstance(e, int | float) for e in v):
                        if r is not None:
                            for i, e in enumerate(v):
                                leaf(path + (name, i), r, e)
                    else:
                        walk(v, path + (name,), sub)
                elif r is not None:  # a value without a range has nothing to check
                    leaf(path + (name,), r, v)
        elif isinstance(obj, dict):
            for k, v in obj.items():
                sub = _below(pats, k)
                if sub != []:
                    walk(v, path + (k,), sub)
        elif isinstance(obj, list | tuple):
            for i, v in enumerate(obj):
                walk(v, path + (i,), None)

    walk(deck, (), None if paths is None else [tuple(p) for p in paths])
    for msg in found:
        warnings.warn(msg, UserWarning, stacklevel=3)
    return found


def _below(pats: list[tuple[str, ...]] | None, key: Any) -> list[tuple[str, ...]] | None:
    """The parts of the paths ``pats`` left below ``key`` (``*`` matches any key): None
    when one of them ends there (everything below is checked), [] when none reaches it."""
    if pats is None:
        return None
    out = []
    for p in pats:
        if p[0] == "*" or p[0] == key:
            if len(p) == 1:
                return None
            out.append(p[1:])
    return out


def memory_limit() -> int:
    """The memory (bytes) a computation may take: ``GEARDYN_MAX_MEMORY`` or 4 GB.

    Returns
    -------
    int
        The limit in bytes.
    """
    text = os.environ.get("GEARDYN_MAX_MEMORY", "").strip()
    if not text:
        return DEFAULT_MEMORY
    try:
        return int(float(text))
    except ValueError:
        pass
    from .units import parse_quantity, registry

    try:
        n, u = parse_quantity(text)
        return int(registry().Quantity(n, u).to("byte").magnitude)
    except Exception:
        raise ValueError(f"GEARDYN_MAX_MEMORY = {show(text)}: expected bytes, e.g. 8e9 or "
                         "'8 GB'") from None


def check_memory(need: float, what: str) -> None:
    """Refuse a computation that would need more than :func:`memory_limit`.

    Parameters
    ----------
    need : float
        Estimated bytes.
    what : str
        What needs them, for the message (names the deck field that drives the size).

    Raises
    ------
    MemoryLimitError
        When ``need`` exceeds the limit.
    """
    limit = memory_limit()
    if need > limit:
        raise MemoryLimitError(
            f"{what}: needs about {need / 1e9:.3g} GB, more than the limit of "
            f"{limit / 1e9:.3g} GB (raise it with the environment variable "
            "GEARDYN_MAX_MEMORY, e.g. GEARDYN_MAX_MEMORY='16 GB')")


class MemoryLimitError(ValueError):
    """A computation refused before it starts: it would exceed the memory limit."""


def estimate_memory(gb: Any, forced: bool = False) -> tuple[float, str]:
    """Bytes a model (and its forced response) will take, and the deck field that drives it.

    A deliberately generous estimate from the sizes alone (DOFs, speeds, excitations,
    outputs), computed before anything is allocated.

    Parameters
    ----------
    gb : geardyn.model.Gearbox
        The validated gearbox.
    forced : bool
        Include the forced response over the deck's speeds.

    Returns
    -------
    tuple
        (bytes, what: the deck fields behind the size, for a message).
    """
    n_dof = 6 * sum(sum(s.elements for s in sh.sections) + len(sh.sections)
                    for sh in gb.shafts.values())
    if n_dof <= 2000:  # dense eigen-solution: K, M, the modes and LAPACK work arrays
        need, n_modes = 5.0 * 8 * n_dof**2, n_dof
    else:  # sparse: assembly, LU fill of shift-invert, 60 Lanczos vectors
        need, n_modes = 4000.0 * n_dof + 3 * 8 * 60 * n_dof, 60
    what = f"shafts.*.sections.*.elements ({n_dof} DOFs)"
    r = gb.response
    if forced and r is not None:
        n_exc = sum(m.ltca.orders if m.ltca is not None and m.ltca.ste else len(m.ste)
                    for m in gb.meshes.values()) or 1
        n_out = 4 * len(gb.meshes) + 6 * len(gb.bearings) + len(r.dofs)
        n_speed = len(r.speeds)
        if r.solver == "direct":
            n_modes = max(n_modes, 40)
        # per speed and excitation: modal factors and outputs, complex, with temporaries,
        # the dataset and its copies written to netCDF and CSV
        need += 16.0 * 4 * n_speed * n_exc * (n_modes + n_out)
        what = (f"response.speed.count ({n_speed} speeds) x {n_exc} excitations, "
                f"{what}")
    return need, what
