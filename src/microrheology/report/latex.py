"""LaTeX for paper/generated: \\newcommand macro files, tables, number formats.

A macro file whose values need campaign data is a ``MacroFile``: its macro names are listed once,
the real text is written from a dict that must carry exactly those names, and the placeholder
text (no data yet) from the same names, so the two cannot drift apart.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, Mapping, Sequence

NO_DATA = "no campaign data\n"  # a table's text without campaign data


def macros(values: Mapping[str, object], comment: str = "") -> str:
    r"""``\newcommand{\Name}{value}``, one a line, in the order of ``values``; ``comment`` first."""
    return comment + "".join(rf"\newcommand{{\{k}}}{{{v}}}" + "\n" for k, v in values.items())


@dataclass(frozen=True)
class MacroFile:
    """The macros of one generated file: ``names`` in file order, ``placeholder_values`` for the
    names whose no-data value is not ``--``, and the comment line of the no-data text."""

    names: tuple[str, ...]
    placeholder_values: Mapping[str, str] = field(default_factory=dict)
    placeholder_comment: str = ""

    def text(self, values: Mapping[str, object]) -> str:
        if list(values) != list(self.names):
            raise ValueError(f"macro names {list(values)} differ from {list(self.names)}")
        return macros(values)

    def placeholder(self) -> str:
        return macros({k: self.placeholder_values.get(k, "--") for k in self.names}, self.placeholder_comment)


def booktabs(colspec: str, header: str, rows: Iterable[str]) -> str:
    r"""A booktabs tabular, ``\toprule`` and ``\midrule`` on the lines of the spec and header."""
    return "\n".join([rf"\begin{{tabular}}{{{colspec}}}\toprule", header + r"\\ \midrule", *rows,
                      r"\bottomrule\end{tabular}"]) + "\n"


def hline_table(colspec: str, header: str, rows: Iterable[str], footer: Sequence[str] = ()) -> str:
    r"""A tabular ruled by ``\hline``: header, rows, then the ``footer`` rows under a rule."""
    foot = [r"\hline", *footer] if footer else []
    return "\n".join([rf"\begin{{tabular}}{{{colspec}}}", r"\hline", header, r"\hline", *rows, *foot,
                      r"\hline", r"\end{tabular}"]) + "\n"


def longtable(colspec: str, header: str, rows: Iterable[str]) -> str:
    """A longtable with a repeated header."""
    return "\n".join([rf"\begin{{longtable}}{{{colspec}}}", rf"\toprule {header}\\ \midrule \endhead", *rows,
                      r"\bottomrule\end{longtable}"]) + "\n"


def sci_math(x: float) -> str:
    r"""2 significant digits in math mode, ``$m\times10^{e}$`` from 10^3 (10^-3) on, else 3 digits."""
    m, ex = f"{x:.2g}e0".split("e")[:2]
    return f"${m}\\times10^{{{int(ex)}}}$" if abs(int(ex)) >= 3 else f"{x:.3g}"


def sci(x: float, digits: int = 2) -> str:
    r"""``m\times10^{e}`` with ``digits`` significant digits (no math delimiters)."""
    m, e = f"{x:.{digits - 1}e}".split("e")
    return f"{m}\\times10^{{{int(e)}}}"


def sig(x: float, digits: int = 3) -> str:
    """``digits`` significant digits, integers from 10^digits on, ``--`` for nan / inf."""
    if not math.isfinite(x):
        return "--"
    if abs(x) >= 10 ** digits:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def value_error(x: float, dx: float) -> str:
    """Value +- error without exponents: integers from 1000 on."""
    return f"{x:.0f}$\\pm${dx:.0f}" if x >= 1000 else f"{x:.3g}$\\pm${dx:.2g}"


def measured(x: float, dx: float) -> str:
    """Value +- error, the value to the error's second significant digit (107.25, 0.38 -> 107.25+-0.38;
    107.6, 2.3 -> 107.6+-2.3)."""
    if not (math.isfinite(dx) and dx > 0):
        return f"{x:.4g}"
    decimals = max(0, 1 - math.floor(math.log10(dx)))
    return f"{x:.{decimals}f}$\\pm${dx:.{decimals}f}"


def tt(name: str) -> str:
    r"""``\texttt`` of a Python name, underscores escaped."""
    return "\\texttt{" + name.replace("_", "\\_") + "}"
