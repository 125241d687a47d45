"""Fixed, deterministic formatting of exact and float scalars.

Two styles: the paper's exact style (``1/2``, ``-3``) for integer and small-rational
structures, and decimals with ``SIGNIFICANT_DIGITS`` significant digits (``0.3472``) for
real-valued ones. Only the printing rounds: the exact values still drive the maths.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from resolver_circuits.core.linalg import Scalar

#: Significant digits of a printed real coefficient: four digits resolve 0.05%, finer than the
#: 0.1% resistors the circuit is built from, so an equation can be checked against a drawing.
SIGNIFICANT_DIGITS = 4


def format_scalar(x: Scalar, decimal: bool = False) -> str:
    """``1/2`` for fractions, ``-3`` for integers, ``0.123457`` (6 digits) for floats;
    with ``decimal``, every value as a decimal of ``SIGNIFICANT_DIGITS`` digits."""
    if decimal:
        return format_decimal(x)
    if isinstance(x, Fraction):
        return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"
    text = f"{x:.6g}"
    return "0" if text == "-0" else text


def format_decimal(x: Scalar) -> str:
    """``0.3472``, ``12.5``, ``1.235e-05``: ``SIGNIFICANT_DIGITS`` significant digits."""
    text = f"{float(x):.{SIGNIFICANT_DIGITS}g}"
    return "0" if text == "-0" else text


def format_vector(values: Sequence[Scalar], decimal: bool = False) -> str:
    return "[" + ", ".join(format_scalar(x, decimal) for x in values) + "]"


def to_json_number(x: Scalar, decimal: bool = False) -> int | float | str:
    """Integers as ints, other fractions as ``"p/q"`` strings, floats as floats; with
    ``decimal`` (real-valued structures), every non-integer as a float."""
    if isinstance(x, Fraction):
        if x.denominator == 1:
            return x.numerator
        return float(x) if decimal else f"{x.numerator}/{x.denominator}"
    return float(x)
