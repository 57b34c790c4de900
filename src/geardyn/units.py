"""Units at the boundary: one pint registry, created on first use (pint is slow to load).

Inside geardyn every number is SI. Deck values may be plain numbers (taken as SI) or
strings with units ("15 mm", "2e9 N/m", "20 deg"). A quantity string is a number and a
unit and nothing else: the number is matched by a regular expression of bounded length
and only the unit is looked up in pint (pint never evaluates an expression written in a
deck, so ``"10**10**10 mm"`` is refused at once instead of computed).
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

MAX_TEXT = 80  # longest value echoed in an error message (longer ones are shortened)

# A decimal float literal (at most 40 characters of digits, sign, point, exponent),
# optional space, then a unit expression of names, '*', '/', '^', '**', '.', digits
# (exponents), parentheses and spaces: "2e9 N/m", "20 deg", "7850 kg/m^3", "1.5e8 N*m/rad".
_NUMBER = r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]{1,3})?"  # ASCII digits
_QUANTITY = re.compile(rf"\s*(?P<num>{_NUMBER})\s*(?P<unit>[A-Za-zµμΩ°_][\w µμΩ°*/^().-]*)?\s*")
_UNIT_TOKEN = re.compile(r"[A-Za-zµμΩ°_]\w*|\*\*|[*/^()]|[+-]?\d{1,2}|\s+|\.")


@lru_cache(maxsize=1)
def registry():
    """The package's pint UnitRegistry."""
    import pint

    return pint.UnitRegistry()


def shorten(text: str, limit: int = MAX_TEXT) -> str:
    """``text`` cut to ``limit`` characters, with "…" when something was cut.

    Parameters
    ----------
    text : str
        Any text (a value echoed in an error message).
    limit : int
        The most characters kept.

    Returns
    -------
    str
        The text, or its first ``limit`` characters and "…".
    """
    return text if len(text) <= limit else text[:limit] + "…"


def show(value: object) -> str:
    """``repr(value)`` for an error message, shortened to MAX_TEXT characters.

    Parameters
    ----------
    value : object
        The value to echo (also one nested too deeply to print).

    Returns
    -------
    str
        At most MAX_TEXT characters and "…".
    """
    try:
        return shorten(repr(value))
    except RecursionError:
        return "[...] (nested too deeply)"


def _finite(x: float, unit: str) -> float:
    if not math.isfinite(x):
        raise ValueError(f"expected a finite quantity in {unit}")
    return x


@lru_cache(maxsize=512)
def _unit(text: str):
    """The pint Unit of a unit expression (names and * / ^ ** only), or ValueError."""
    import pint

    pos = 0
    while pos < len(text):
        m = _UNIT_TOKEN.match(text, pos)
        if m is None:
            raise ValueError(f"unexpected {text[pos]!r} in the unit")
        pos = m.end()
    try:
        return registry().parse_units(text)
    except pint.errors.UndefinedUnitError as exc:
        raise ValueError(f"unknown unit ({exc})") from None
    except Exception:  # pint's parser raises many kinds (TokenError, ...)
        raise ValueError("not a unit") from None


def parse_quantity(text: str) -> tuple[float, object | None]:
    """The (number, pint Unit or None) of a quantity string "NUMBER [UNIT]".

    Parameters
    ----------
    text : str
        A decimal number (at most 40 characters) followed by an optional unit expression.

    Returns
    -------
    tuple
        The number as a float, and the unit (None when the string holds no unit).

    Raises
    ------
    ValueError
        When the string is not a number followed by a unit.
    """
    m = _QUANTITY.fullmatch(text)
    if m is None or len(m["num"]) > 40:
        raise ValueError("expected a number and a unit")
    unit = (m["unit"] or "").strip()
    return float(m["num"]), (_unit(unit) if unit else None)


@lru_cache(maxsize=512)
def _factor(u, unit: str) -> float | None:
    """pint's factor from unit ``u`` to ``unit`` where the conversion is a product
    (pint converts those as magnitude * factor, so number * factor is its result bit for
    bit), else None (offset units such as degC, other dimensions: left to pint and its
    messages). A pure function of two immutable units."""
    ureg = registry()
    try:
        target = ureg.parse_units(unit)
        if not (ureg.Quantity(1.0, u)._is_multiplicative
                and ureg.Quantity(1.0, target)._is_multiplicative):
            return None
        return float(ureg.Quantity(1.0, u).to(target).magnitude)
    except Exception:  # DimensionalityError and the rest: the full path says why
        return None


def to_si(value: object, unit: str) -> float:
    """``value`` (number in SI, or a string with units) converted to ``unit``.

    Raises ValueError with a message that says what is expected. A string must carry a
    unit of the right dimension: ``"90"`` where an angle is expected is refused (a plain
    number without quotes is SI).
    """
    if type(value) is float and value - value == 0.0:  # the usual case: a finite SI float
        return value
    if isinstance(value, bool):
        raise ValueError(f"expected a quantity in {unit}, got a boolean")
    if isinstance(value, int):
        if abs(value) > 10**300:
            raise ValueError(f"expected a finite quantity in {unit}")
        return _finite(float(value), unit)
    if isinstance(value, float):
        return _finite(value, unit)
    if not isinstance(value, str):
        raise ValueError(f"expected a number (SI) or a string with units of {unit}")
    import pint

    text = value.strip()
    try:
        number, u = parse_quantity(text)
    except ValueError as exc:
        raise ValueError(f"expected a quantity in {unit} such as '12 {unit}' (a number and "
                         f"a unit): {exc}") from None
    if u is None:
        raise ValueError(f"expected a quantity in {unit}, got a number without units in a "
                         f"string (write '{shorten(text)} {unit}', or the plain number "
                         f"{shorten(text)} in {unit})")
    factor = _factor(u, unit)
    if factor is not None:
        return _finite(number * factor, unit)
    target = registry().parse_units(unit)
    ureg = registry()
    try:
        x = float(ureg.Quantity(number, u).to(target).magnitude)
    except pint.errors.DimensionalityError:
        want = "an angle" if unit == "rad" else ureg.get_dimensionality(target)
        raise ValueError(f"expected a quantity in {unit} (dimension {want}), got "
                         f"{shorten(str(u))} ({ureg.get_dimensionality(u)})") from None
    except Exception:  # e.g. offset units (degC) in a product
        raise ValueError(f"expected a quantity in {unit}, could not convert it") from None
    return _finite(x, unit)
