"""Text of polynomials, transfer functions and Markdown tables, for the tool and the report."""

from typing import Any, Iterable, Sequence

from pm_muscle_sim.model import units


def polynomial(coefficients: Sequence[float], digits: int = 4, variable: str = 's') -> str:
    """Return ``coefficients`` (descending powers) as text: ``0.073 s^2 − 110.5 s − 143.5``.

    Coefficients are shown to ``digits`` significant digits, zero terms are left out, and
    minus signs are typographic (U+2212).
    """
    degree = len(coefficients) - 1
    terms = []
    for power, c in zip(range(degree, -1, -1), coefficients):
        if abs(c) < 1e-12:
            continue
        name = '' if power == 0 else (variable if power == 1 else f'{variable}^{power}')
        terms.append(f'{c:.{digits}g}{" " + name if name else ""}')
    text = ' + '.join(terms).replace('+ -', '− ') or '0'
    return '−' + text[1:] if text.startswith('-') else text


def transfer_function(system: Any, digits: int = 4) -> str:
    """Return a SISO ``system`` (a Rational or python-control's) as ``(num)/(den)`` text."""
    from pm_muscle_control.core.rational import Rational   # numpy: not for --help
    system = Rational.of(system)
    return (f'({polynomial(list(system.numerator), digits)})/'
            f'({polynomial(list(system.denominator), digits)})')


def mm_range(values: Sequence[float]) -> str:
    """Return the range of ``values`` [m] in mm as text: ``0.72–1.03``, or one figure."""
    low, high = units.m_to_mm(min(values)), units.m_to_mm(max(values))
    return f'{low:.2f}' if f'{low:.2f}' == f'{high:.2f}' else f'{low:.2f}–{high:.2f}'


def _row(cells):
    """Return one Markdown table row of ``cells`` (strings)."""
    return '| ' + ' | '.join(cells) + ' |' if cells[0] else '| | ' + ' | '.join(cells[1:]) + ' |'


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[str]]) -> list[str]:
    """Return the lines of a Markdown table: the header, its rule, one line per row."""
    return [_row(header), '|' + '---|' * len(header)] + [_row(row) for row in rows]


def heading(title: str) -> list[str]:
    """Return the lines that open a report section."""
    return [f'## {title}', '']


def frequency_span(frequencies: Sequence[float]) -> str:
    """Return where a list of frequencies lies: ``4.6 rad/s`` or ``1.4–22 rad/s``."""
    low, high = min(frequencies), max(frequencies)
    return f'{low:.3g} rad/s' if f'{low:.3g}' == f'{high:.3g}' else f'{low:.3g}–{high:.3g} rad/s'
