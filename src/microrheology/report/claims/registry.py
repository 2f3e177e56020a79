"""A claim of the claims table as a typed record, the registry of the table's parts, the table and
its counts.

A ``Claim`` holds the paper's words and where they are printed, our number, the verdict and the
rule (with its thresholds) that gave it, and its kind: a claim of the paper (``PAPER``: one row per
distinct statement; the fits, boxes, frames and formulations that test it are its numbers), a
check of our own models and runs (``OWN``), or an error of the printed text (``PRINTED``: a typo
or a wrong definition, not a physics statement that the data could contradict). A claim of the
paper judged on the reconstructed Eq. (2) (the printed one diverges: one ``PRINTED`` row) has
``basis`` RECONSTRUCTED and is counted apart, so that the counts say how many claims fail for
their own reasons. Each part of the
paper has a module (``schematic``, ``kinetic``, ``fits``, ``curves``, ``large_forces``,
``host``) whose ``claims(campaign)`` returns its rows; ``PARTS`` lists them in table order.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterable, Sequence

from microrheology.report import latex
from microrheology.report.claims.margins import AT_THRESHOLD

PAPER, OWN, PRINTED = "paper", "own", "printed"
KINDS = (PAPER, OWN, PRINTED)
#: verdicts: reproduced, contradicted, partly (the rule says which part), open (our data cannot
#: decide), open at the threshold (``margins``: within one error of the rule's threshold), note (a
#: number of ours, no claim: own checks only), error (a printed-text error)
VERDICTS = {PAPER: ("yes", "no", "partly", "open", AT_THRESHOLD),
            OWN: ("yes", "no", "partly", "open", AT_THRESHOLD, "note"), PRINTED: ("error",)}
#: what a paper claim is judged on: the paper's own equations and data (""), or the reconstructed
#: Eq. (2) that the report uses because the printed one diverges
RECONSTRUCTED = "reconstructed"
BASES = ("", RECONSTRUCTED)
#: verdict -> the suffix of its count macro (LaTeX macro names take letters only)
VERDICT_MACRO = {"yes": "Yes", "no": "No", "partly": "Partly", "open": "Open", AT_THRESHOLD: "AtThreshold",
                 "note": "Note", "error": "Error"}


@dataclass(frozen=True)
class Claim:
    """One row of the claims table (LaTeX in every text field)."""

    key: str  # stable identifier, e.g. "mct.thinning"
    part: str  # the part of the paper, e.g. "Schematic model"
    where: str  # where the paper says it: section, figure or equation
    words: str  # the paper's words (or what our check asks)
    number: str  # our number
    verdict: str
    rule: str  # the rule that turns the words into the verdict, with its thresholds
    kind: str = PAPER
    basis: str = ""  # RECONSTRUCTED: judged on the reconstructed Eq. (2) (paper claims only)

    def __post_init__(self):
        for name in ("where", "words", "number", "rule"):  # a "\t" or "\v" meant as LaTeX, written unescaped
            if any(ord(ch) < 32 for ch in getattr(self, name)):
                raise ValueError(f"{self.key}: {name} holds a control character (an unescaped backslash?)")
        if self.basis not in BASES:
            raise ValueError(f"{self.key}: basis {self.basis!r} is not one of {BASES}")
        if self.basis and self.kind != PAPER:
            raise ValueError(f"{self.key}: only a claim of the paper rests on a reconstruction (kind {self.kind!r})")
        if self.kind not in KINDS:
            raise ValueError(f"{self.key}: kind {self.kind!r} is not one of {KINDS}")
        if self.verdict not in VERDICTS[self.kind]:
            raise ValueError(f"{self.key}: verdict {self.verdict!r} is not one of {VERDICTS[self.kind]} ({self.kind})")


@dataclass(frozen=True)
class Part:
    """One part of the paper: its name in the table and the function that returns its claims
    (``claims(campaign)``; ``campaign`` is None without campaign data, where ``needs_data``
    parts are replaced by one open row)."""

    name: str
    claims: Callable
    needs_data: bool = True


def no_data_claim(part: Part) -> Claim:
    return Claim(f"{part.name}.no-data", part.name, "--", f"all claims of this part ({part.name})",
                 "no campaign data", "open", r"run \texttt{make data}")


def collect(parts: Sequence[Part], campaign) -> list[Claim]:
    """Every part's claims, in order (``no_data_claim`` for a data part without a campaign);
    keys must be unique."""
    out: list[Claim] = []
    for part in parts:
        out += [no_data_claim(part)] if part.needs_data and campaign is None else list(part.claims(campaign))
    keys = [c.key for c in out]
    if len(set(keys)) != len(keys):
        raise ValueError(f"claim keys repeat: {sorted(k for k in set(keys) if keys.count(k) > 1)}")
    return out


KIND_LABEL = {PAPER: "", OWN: r"\emph{own:} ", PRINTED: r"\emph{text:} "}
BASIS_LABEL = {"": "", RECONSTRUCTED: r" \emph{(reconstructed Eq.~(2))}"}
#: the table's columns: where, words, number, verdict, rule (ragged right: long numbers and the
#: verdict "partly" would overfill justified narrow columns)
COLUMNS = (0.08, 0.26, 0.28, 0.075, 0.215)  # sum 0.91, as before: the column gaps take the rest


def verdict_cell(verdict: str) -> str:
    if verdict == AT_THRESHOLD:
        return r"\textbf{open} {\footnotesize(at the thres\-hold)}"
    return rf"\textbf{{{verdict}}}"


def claims_table(claims: Iterable[Claim]) -> str:
    """A longtable, one block per part (a header line), one row per claim."""
    body, part = [], None
    for c in claims:
        if c.part != part:
            part = c.part
            body.append(rf"\multicolumn{{5}}{{l}}{{\textbf{{{part}}}}}\\")
        body.append(f"{KIND_LABEL[c.kind]}{c.where} & {c.words}{BASIS_LABEL[c.basis]} & {c.number} & "
                    f"{verdict_cell(c.verdict)} & {c.rule}\\\\")
    spec = "".join(rf">{{\raggedright\arraybackslash}}p{{{w:g}\textwidth}}" for w in COLUMNS)
    return latex.longtable(spec, "where & the paper says & our number & verdict & rule", body)


def count_macros(claims: Sequence[Claim]) -> dict:
    r"""``\ClaimsPaperYes`` ... : per kind the number of rows per verdict, and the totals; for the
    claims of the paper also apart by basis: ``\ClaimsOwnReasonNo`` ... (judged on the paper's own
    equations and data) and ``\ClaimsReconstructedYes`` ... (on the reconstructed Eq. (2))."""
    out = {}
    for kind in KINDS:
        rows = [c for c in claims if c.kind == kind]
        name = kind.capitalize()
        out[f"Claims{name}Total"] = len(rows)
        if kind != PRINTED:
            out.update({f"Claims{name}{VERDICT_MACRO[v]}": sum(c.verdict == v for c in rows) for v in VERDICTS[kind]})
    paper = [c for c in claims if c.kind == PAPER]
    for basis, name in (("", "OwnReason"), (RECONSTRUCTED, "Reconstructed")):
        rows = [c for c in paper if c.basis == basis]
        out[f"Claims{name}Total"] = len(rows)
        out.update({f"Claims{name}{VERDICT_MACRO[v]}": sum(c.verdict == v for c in rows) for v in VERDICTS[PAPER]})
    return out
