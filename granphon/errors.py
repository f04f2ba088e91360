"""granphon's own exception type.

Every check on user input raises :class:`GranphonError`, a :class:`ValueError`,
whose message names the problem and the fix.  Answers that are right but easy to
misread (a packing with mechanisms, a continuum model that misses lattice branches)
come with a :class:`GranphonWarning`.
"""

from __future__ import annotations

import math

__all__ = [
    "GranphonError",
    "ReadOnlyError",
    "GranphonWarning",
    "MechanismWarning",
    "LongWaveWarning",
    "check_positive",
    "check_nonnegative",
    "check_int",
]


class GranphonError(ValueError):
    """Bad input to granphon: the message says what is wrong and how to fix it."""


class ReadOnlyError(GranphonError, AttributeError):
    """An attempt to change an immutable granphon object (also an AttributeError, as
    for any read-only attribute); the message says what to build instead."""


class GranphonWarning(UserWarning):
    """A valid input whose answer needs a word of explanation (the message gives it)."""


class MechanismWarning(GranphonWarning):
    """The packing has mechanisms: zero-frequency branches at k != 0 (free rotations,
    beads held by too few contacts, parts that do not touch); see
    :func:`granphon.mechanisms.zero_mode_report`."""


class LongWaveWarning(GranphonWarning):
    """More branches leave omega = 0 in the lattice than in a continuum model (gear
    modes of a frictional packing have no continuum counterpart); see
    :func:`granphon.longwave.long_wave_branches`."""


def _as_float(name: str, value) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise GranphonError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(out):
        raise GranphonError(f"{name} must be finite, got {value!r}")
    return out


def check_positive(name: str, value: object) -> float:
    """``value`` as a float, or a :class:`GranphonError` unless it is finite and > 0.
    ``name`` should carry the SI unit, e.g. ``"diameter (m)"``."""
    out = _as_float(name, value)
    if out <= 0:
        raise GranphonError(f"{name} must be a positive finite number, got {value!r}")
    return out


def check_nonnegative(name: str, value: object) -> float:
    """``value`` as a float, or a :class:`GranphonError` unless it is finite and >= 0."""
    out = _as_float(name, value)
    if out < 0:
        raise GranphonError(f"{name} must not be negative, got {value!r}")
    return out


def check_int(name: str, value: object, minimum: int) -> int:
    """``value`` as an int, or a :class:`GranphonError` unless it is an integer >= minimum."""
    try:
        out = int(value)
    except (TypeError, ValueError, OverflowError):
        raise GranphonError(f"{name} must be an integer >= {minimum}, got {value!r}") from None
    if out != value or out < minimum:
        raise GranphonError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return out
