"""Number formatting and Markdown tables shared by the report and the comparison."""

from __future__ import annotations

import math
from collections.abc import Sequence

DASH = "—"
_DURATION_UNITS = ((1.0, "s"), (1e-3, "ms"), (1e-6, "µs"), (1e-9, "ns"))


def duration(seconds: float) -> str:
    """A time with three significant digits in the largest unit it reaches, e.g. "258 µs"."""
    if not math.isfinite(seconds) or seconds <= 0:
        return DASH if seconds != 0 else "0 s"
    scale, unit = next((u for u in _DURATION_UNITS if seconds >= u[0]), _DURATION_UNITS[-1])
    return f"{seconds / scale:.3g} {unit}"


def scientific(value: float | None, unit: str = "") -> str:
    """``2.1e-10 m``-style value, or a dash for None."""
    if value is None:
        return DASH
    return (f"{value:.1e} {unit}" if value != 0 else f"0 {unit}").strip()


def ratio(value: float | None) -> str:
    """A ratio with three significant digits ("0.0163", "93.4", "3,380"); dash for None."""
    return DASH if value is None else f"{value:,.0f}" if abs(value) >= 1000 else f"{value:.3g}"


def factor(value: float | None) -> str:
    """A ratio with a times sign, e.g. "93.4x"; dash for None."""
    return DASH if value is None else f"{ratio(value)}x"


def percent(value: float | None) -> str:
    """A fraction as a percentage without trailing zeros, e.g. "96 %"; dash for None."""
    return DASH if value is None else f"{100 * value:.4g} %"


def signed_percent(change: float | None) -> str:
    """A relative change as "+12.3 %" / "-4.1 %"; dash for None."""
    return DASH if change is None else f"{100 * change:+.1f} %"


def markdown_table(
    header: Sequence[str], rows: Sequence[Sequence[str]], *, numeric: bool = True
) -> str:
    """A GitHub Markdown table; with ``numeric`` all columns but the first are right-aligned."""
    align = [":---"] + ["---:" if numeric else ":---"] * (len(header) - 1)
    lines = [header, align, *rows]
    return "\n".join("| " + " | ".join(cells) + " |" for cells in lines) + "\n"
