"""Argument types of the command line: a bad number is a usage error naming its option.

``type=positive("m")`` makes argparse itself refuse ``--diameter -1`` with
``argument --diameter: the value (m) must be a positive finite number, got '-1'``
(exit 2, before any work), through the checks of :mod:`granphon.errors`.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

from ..errors import GranphonError, check_nonnegative, check_positive

__all__ = ["positive", "nonnegative", "finite", "vector3"]


def _finite(name: str, value) -> float:
    try:
        out = float(value)
    except ValueError:
        raise GranphonError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(out):
        raise GranphonError(f"{name} must be a finite number, got {value!r}")
    return out


def _typed(check: Callable[[str, object], float], unit: str) -> Callable[[str], float]:
    name = f"the value ({unit})" if unit else "the value"

    def parse(text: str) -> float:
        try:
            return check(name, text)
        except GranphonError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


def positive(unit: str = "") -> Callable[[str], float]:
    """An argparse ``type``: a finite number > 0 in ``unit``."""
    return _typed(check_positive, unit)


def nonnegative(unit: str = "") -> Callable[[str], float]:
    """An argparse ``type``: a finite number >= 0 in ``unit``."""
    return _typed(check_nonnegative, unit)


def finite(unit: str = "") -> Callable[[str], float]:
    """An argparse ``type``: any finite number in ``unit``."""
    return _typed(_finite, unit)


def vector3(text: str) -> tuple[float, float, float]:
    """An argparse ``type``: a non-zero Cartesian vector written ``x,y,z`` (``1,1,1``)."""
    parts = text.replace(" ", "").split(",")
    fix = "give three comma-separated Cartesian components, e.g. 1,0,0 or 1,1,1"
    try:
        vec = tuple(_finite("a component", p) for p in parts)
    except GranphonError as exc:
        raise argparse.ArgumentTypeError(f"cannot read {text!r} ({exc}): {fix}") from None
    if len(vec) != 3:
        raise argparse.ArgumentTypeError(f"{text!r} has {len(vec)} component(s): {fix}")
    if not any(vec):
        raise argparse.ArgumentTypeError(f"{text!r} has zero length (no direction): {fix}")
    return vec
