"""Fail the paper build on what a reader would see broken.

In the LaTeX logs: undefined citations or references, missing files, and floats taller than the
page ("Float too large", which cuts off the figure's bottom and its caption). In the sources
(``paper/*.tex``, ``paper/sections/*.tex``) against the macros of ``paper/generated/*.tex``: a
generated macro used in the text whose value is a placeholder ("--", "nan", "inf", empty), or a
word (e.g. "none") used in math mode, as in "$F_{ex}=\\HHAffordableForce$". PLACEHOLDERS=ok (a draft
build without campaign data, as in tools/run_notebooks.py) skips the macro check. In the claims
table (between the CLAIMS_BEGIN and CLAIMS_END lines that paper/sections/claims.tex writes to
the log): an overfull hbox wider than OVERFULL_MAX_PT.
Usage: python tools/check_latex_log.py paper/main.log paper/reproduction.log
"""
import os
import re
import sys
from pathlib import Path

BAD = [
    re.compile(r"Citation `[^']*' .*undefined"),
    re.compile(r"Reference `[^']*' .*undefined"),
    re.compile(r"There were undefined (references|citations)"),
    re.compile(r"File `[^']*' not found"),
    re.compile(r"Float too large for page by [0-9.]+pt"),
]
#: the claims table's narrow columns must not overfill: a verdict or a number running into the next
#: column is unreadable; 1 pt is below what the eye sees, above rounding in TeX's line breaking
OVERFULL_MAX_PT = 1.0
CLAIMS_BEGIN, CLAIMS_END = "CLAIMS-TABLE-BEGIN", "CLAIMS-TABLE-END"
OVERFULL = re.compile(r"Overfull \\hbox \(([0-9.]+)pt too wide\)[^\n]*")
PLACEHOLDER_VALUES = {"--", "nan", "inf", "-inf", "NaN", "None", ""}
MACRO_DEF = re.compile(r"\\newcommand\{\\([A-Za-z]+)\}\{(.*)\}\s*$")


def log_problems(text: str) -> list[str]:
    return [m.group(0) for pattern in BAD for m in pattern.finditer(text)]


def claims_table_overfull(text: str) -> list[str]:
    """The overfull hboxes wider than OVERFULL_MAX_PT between the claims table's log markers."""
    out = []
    for block in re.findall(rf"{CLAIMS_BEGIN}(.*?){CLAIMS_END}", text, flags=re.S):
        out += [f"claims table: {m.group(0)}" for m in OVERFULL.finditer(block) if float(m.group(1)) > OVERFULL_MAX_PT]
    return out


def generated_macros(folder: Path) -> dict[str, str]:
    """name -> value of every one-line \\newcommand in the generated files."""
    out = {}
    for f in sorted(Path(folder).glob("*.tex")):
        for line in f.read_text().splitlines():
            if m := MACRO_DEF.match(line.strip()):
                out[m.group(1)] = m.group(2)
    return out


def macro_uses(text: str):
    """(macro name, in math mode) for every control word of a TeX source, comments dropped; math
    mode from the unescaped $ before it and \\[ ... \\]."""
    text = re.sub(r"(?<!\\)%.*", "", text)
    math = False
    for m in re.finditer(r"\\\$|\$|\\\[|\\\]|\\([A-Za-z]+)", text):
        tok = m.group(0)
        if tok == "$":
            math = not math
        elif tok in ("\\[", "\\]"):
            math = tok == "\\["
        elif tok != "\\$":
            yield m.group(1), math


def placeholder_leaks(sources: dict[str, str], macros: dict[str, str]) -> list[str]:
    """"file: \\Name = 'value'" for each generated macro that prints a placeholder into the text."""
    leaks = []
    for name, text in sources.items():
        for macro, in_math in macro_uses(text):
            if macro not in macros:
                continue
            value = macros[macro].strip()
            if value in PLACEHOLDER_VALUES or (in_math and re.fullmatch(r"[A-Za-z ]+", value)):
                leaks.append(f"{name}: \\{macro} = {value!r}" + (" in math mode" if in_math else ""))
    return sorted(set(leaks))


def paper_sources(paper: Path) -> dict[str, str]:
    return {str(f): f.read_text() for f in [*sorted(paper.glob("*.tex")), *sorted((paper / "sections").glob("*.tex"))]}


def main(paths):
    failed = False
    for path in paths:
        text = open(path, errors="replace").read()
        for problem in log_problems(text) + claims_table_overfull(text):
            print(f"{path}: {problem}", file=sys.stderr)
            failed = True
    if os.environ.get("PLACEHOLDERS") != "ok":
        for paper in sorted({Path(p).resolve().parent for p in paths}):
            for leak in placeholder_leaks(paper_sources(paper), generated_macros(paper / "generated")):
                print(f"placeholder in the text: {leak}", file=sys.stderr)
                failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
