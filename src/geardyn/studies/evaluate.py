"""One variant: a pure function of (base deck dict, the variant's (path, value) pairs, what
to evaluate), so that any executor can call it.

The base deck is parsed once per study (``normalise_base``): pint and pydantic turn its
unit strings into SI numbers, and the validated deck is dumped back to a plain dict. A
variant applies its overrides to that dict (the same dotted paths and ``*`` wildcards as
``--set``) and validates it again: the full schema and model checks run for every
variant, but only the variant's own unit strings go through pint (about 0.2 ms per
variant instead of 8 ms for the whole deck). The validated Deck is the same as from the
raw deck (checked in tests/test_studies.py).

Returned per variant (SI unless named): ``summary`` with the keys of ``geardyn run``'s
summary.json flattened (``m12.dte_peak_um``, ``m12.dte_peak_rpm``,
``m12.mesh_force_peak_n``, ``b6.radial_peak_n``, ``b6.axial_peak_n`` ... and
``lowest_frequency_hz``, the lowest non-rigid natural frequency), and ``arrays``: the
first natural frequencies (Hz), the input speeds (rpm), and the combined curves of the
deck's ``response.combine`` over speed (DTE, m; mesh force, N; bearing radial and axial
force, N; named DOFs).
"""

from __future__ import annotations

import json
import math
import warnings
from typing import Any

import numpy as np

from .spec import Evaluate

# The errors that make a variant invalid (recorded as 'failed', the study goes on).
# Anything else is recorded as 'error' (likely a bug) and the study goes on as well.


def toml_inline(v: Any) -> str:
    """``v`` as an inline TOML value, read back exactly by geardyn.deck's --set parser
    (floats by repr, which round-trips)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return {math.inf: "inf", -math.inf: "-inf"}.get(v, "nan")
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(toml_inline(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))} = {toml_inline(x)}"
                               for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {v!r} as TOML")


class ValidatedBase(dict):
    """The SI deck dict of ``normalise_base``: a plain dict (it pickles to workers as
    one) whose type records that it has passed every check of ``parse_deck`` and
    ``to_gearbox``. Knowing that, a variant re-runs the nesting-depth and range checks
    only on the top-level tables its paths change (see ``changed_tables``); the schema
    and model checks still run on the whole variant.

    Not modified once made. ``parsed()`` gives its Deck and Gearbox, parsed on first use
    and kept on it for the tasks of a run (not pickled: a worker parses its copy once)."""

    def parsed(self) -> tuple[Any, Any] | None:
        """(Deck, Gearbox) of this base, parsed on first use and kept; None if it does not
        parse (not a base ``normalise_base`` accepted)."""
        if "_parsed" not in self.__dict__:
            from ..deck import DeckError, parse_deck, to_gearbox

            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", UserWarning)
                    deck = parse_deck(self)
                    self.__dict__["_parsed"] = (deck, to_gearbox(deck))
            except DeckError:
                self.__dict__["_parsed"] = None
        return self.__dict__["_parsed"]

    def elements(self):
        """A ``geardyn.fe.assemble.ElementCache`` holding the base's own build (its
        elements, CSR patterns, mass matrix), made on first use and kept like ``parsed()``
        (its contents depend on this base alone): every task starts from a copy of it
        instead of from nothing. None if the base does not build."""
        if "_elements" not in self.__dict__:
            from ..fe.assemble import ElementCache
            from ..fe.system import build_system

            got, cache = self.parsed(), None
            if got is not None:
                cache = ElementCache()
                try:
                    build_system(got[1], cache)
                except Exception:  # noqa: BLE001 - each variant's build reports it
                    cache = None
            self.__dict__["_elements"] = cache
        return self.__dict__["_elements"]

    def __reduce__(self):
        return (ValidatedBase, (dict(self),))  # the dict alone


def normalise_base(raw: dict) -> ValidatedBase:
    """The base deck as a plain dict of SI numbers: validated once (DeckError if invalid,
    also from the model checks), then dumped (tuples as lists, so paths index them)."""
    from ..deck import parse_deck, to_gearbox

    deck = parse_deck(raw)
    to_gearbox(deck)  # the base itself must be a valid gearbox
    return ValidatedBase(deck.model_dump(mode="json"))


def changed_tables(base: dict, sets) -> set[str] | None:
    """The top-level tables that the (path, value) pairs ``sets`` can change in a
    ``ValidatedBase``; None (check everything) for any other base, or for a path whose
    first key is the ``*`` wildcard."""
    if not isinstance(base, ValidatedBase):
        return None
    tables = {p[0] for p in changed_paths(sets)}
    return None if "*" in tables else tables


def changed_paths(sets) -> list[tuple[str, ...]]:
    """The key paths (``*``: any key) that the (path, value) pairs ``sets`` set, as
    apply_overrides reads them from "PATH=VALUE"."""
    return [tuple(f"{p}=".split("=", 1)[0].strip().split(".")) for p, _ in sets]


def _failed(status: str, exc: BaseException) -> dict:
    return {"status": status, "error": type(exc).__name__, "message": str(exc),
            "summary": {}, "arrays": {}, "names": {}}


class TaskContext:
    """What the variants of one task share, made by ``evaluate_batch`` for the task and
    dropped with it (nothing outlives a task; explicit: a variant uses it only when
    given it).

    - ``deck``, ``gearbox``: the base deck parsed once (key: the ``ValidatedBase`` the
      context was made for; None for another base), so a variant validates only the
      tables it changes (``geardyn.deck.parse_variant``) and takes the unchanged gears
      from the base (``to_gearbox(deck, base)``);
    - ``elements``: a ``geardyn.fe.assemble.ElementCache`` of the elements the variants
      have in common.

    Results are the same, bit for bit, as without it (tests/test_studies.py)."""

    def __init__(self, base: dict, parsed: tuple[Any, Any] | None = None,
                 elements=None):
        from ..fe.assemble import ElementCache

        self.base = base
        self.deck = None
        self.gearbox = None
        # ``elements``: an ElementCache to start from (``ValidatedBase.elements()``, the
        # base's own build), copied: what the task adds stays with the task
        self.elements = elements.copy() if elements is not None else ElementCache()
        if isinstance(base, ValidatedBase):
            # ``parsed``: the (Deck, Gearbox) of the ValidatedBase that ``base`` copies (a
            # task's TaskBase shares its tables), parsed once per run; else parsed here.
            # None: not the base normalise_base accepted, no shortcuts.
            got = parsed if parsed is not None else base.parsed()
            if got is not None:
                self.deck, self.gearbox = got


class TaskBase(ValidatedBase):
    """The ``ValidatedBase`` of one task with the task's ``TaskContext`` (attribute
    ``context``): what ``evaluate_batch`` hands to every ``evaluate_variant`` call of the
    task, so that its variants share the context. Made per task, dropped with it."""

    context: TaskContext

    @classmethod
    def of(cls, base: ValidatedBase) -> TaskBase:
        tb = cls(base)
        tb.context = TaskContext(tb, base.parsed(), base.elements())
        return tb


def evaluate_variant(base: dict, sets, what: Evaluate,
                     context: TaskContext | None = None) -> dict:
    """Modes and/or forced response of the base deck with ``sets`` applied.

    ``base``: the dict of ``normalise_base`` (or the ``TaskBase`` of a task, which
    carries its context); ``sets``: (deck path, value) pairs; ``what``: which results;
    ``context``: what the variants of a task share (made for this ``base``), or None:
    the base's own, if it has one. Returns {"status": "ok" | "failed" | "error", "error",
    "message", "summary": {key: float}, "arrays": {name: ndarray}, "names": {"mesh",
    "bearing", "dof": [...]}}. Never raises for a bad variant.
    """
    from ..deck import DeckError, apply_values, parse_deck, parse_variant, to_gearbox
    from ..dynamics.forced import ResponseError, forced_response
    from ..dynamics.modal import ModalError, solve_modes
    from ..fe.system import build_system
    from ..limits import MemoryLimitError, check_memory, estimate_memory
    from ..model.gearbox import ModelError

    if context is None:
        context = getattr(base, "context", None)
    try:
        raw = apply_values(base, sets)
        with warnings.catch_warnings():  # usual-range warnings: not once per variant
            warnings.simplefilter("ignore", UserWarning)
            changed = changed_tables(base, sets)
            if (context is not None and context.base is base and changed is not None
                    and context.deck is not None and context.gearbox is not None):
                deck = parse_variant(raw, context.deck, changed, changed_paths(sets), base)
                gb = to_gearbox(deck, (context.deck, context.gearbox))
            else:
                gb = to_gearbox(parse_deck(raw, changed))
        r = gb.response
        if what.forced and r is None:
            raise ResponseError("response: missing table: expected [response] with a speed "
                                "range")
        check_memory(*estimate_memory(gb, what.forced))  # refused here, not by the OOM killer
        system = build_system(gb, context.elements if context is not None else None)
        # the same mode count as `geardyn run` (geardyn.pipeline), so summaries agree
        count = r.modes if r is not None and r.modes else None
        if count is None and system.n_dof > 2000:
            count = 60
        modes = solve_modes(system, count=count)
        summary: dict[str, float] = {}
        arrays: dict[str, np.ndarray] = {}
        names: dict[str, list[str]] = {}
        if what.modes:
            f = modes.frequencies_hz
            flex = f[~modes.rigid]
            summary["lowest_frequency_hz"] = float(flex[0]) if flex.size else math.nan
            arrays["natural_frequency"] = np.array(f[: what.frequencies], dtype=float)
        if what.forced:
            assert r is not None  # refused above
            fr = forced_response(gb, system, modes)
            _forced(fr, r.combine, summary, arrays, names)
    except (DeckError, ModelError, ModalError, ResponseError, MemoryLimitError) as exc:
        return _failed("failed", exc)
    except Exception as exc:  # noqa: BLE001 - recorded, and the study goes on
        return _failed("error", exc)
    return {"status": "ok", "error": "", "message": "", "summary": summary, "arrays": arrays,
            "names": names}


def _forced(fr, combine: str, summary: dict, arrays: dict, names: dict) -> None:
    """Combined curves and their peaks (geardyn.dynamics.summary, as `geardyn run`)."""
    from ..dynamics.summary import combined_curves, curves_summary, flat

    c = combined_curves(fr, combine)
    summary.update(flat(curves_summary(c)))
    arrays.update(rpm=c.rpm, dte=c.dte, mesh_force=c.mesh_force,
                  bearing_radial=c.bearing_radial, bearing_axial=c.bearing_axial)
    if c.dof_response is not None:
        arrays["dof_response"] = c.dof_response
    names.update(mesh=c.meshes, bearing=c.bearings, dof=c.dofs)


def evaluate_batch(base: dict, what: Evaluate, batch) -> list[tuple[str, dict]]:
    """[(variant key, result)] for a batch of (key, sets) (the executor pins BLAS). The
    variants of a batch of more than one share a ``TaskContext`` (through the
    ``TaskBase`` they are given), dropped when the batch is done."""
    if len(batch) > 1 and isinstance(base, ValidatedBase):
        base = TaskBase.of(base)
    return [(key, evaluate_variant(base, sets, what)) for key, sets in batch]
