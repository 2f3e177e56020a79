"""LaTeX writers: macro files, placeholders from the same names, tables, number formats."""
import pytest

from microrheology.report import claims, latex

from test_report_claims import synthetic_campaign


def test_macros_and_comment():
    assert latex.macros({"A": 1, "Bc": "x"}, "% c\n") == "% c\n\\newcommand{\\A}{1}\n\\newcommand{\\Bc}{x}\n"


def test_macro_file_checks_names_and_makes_placeholders():
    mf = latex.MacroFile(("A", "B"), {"B": "none"}, "% no data\n")
    assert mf.text({"A": 1, "B": 2}) == "\\newcommand{\\A}{1}\n\\newcommand{\\B}{2}\n"
    assert mf.placeholder() == "% no data\n\\newcommand{\\A}{--}\n\\newcommand{\\B}{none}\n"
    for wrong in ({"A": 1}, {"B": 2, "A": 1}, {"A": 1, "B": 2, "C": 3}):
        with pytest.raises(ValueError):
            mf.text(wrong)


def macro_names(text):
    return [line.split("}")[0].removeprefix("\\newcommand{\\") for line in text.splitlines()
            if line.startswith("\\newcommand")]


def test_placeholder_names_are_the_real_names(tmp_path):
    """Every macro file the claims notebook writes has the same names with and without data."""
    camp = synthetic_campaign(tmp_path)
    drift = claims.drift_comparisons(camp.table)
    _, more = claims.small_force_budget(camp)
    real = {"campaign_numbers.tex": claims.CAMPAIGN_NUMBERS.text(claims.campaign_numbers(camp, tmp_path)),
            "small_force_numbers.tex": claims.SMALL_FORCE_NUMBERS.text(claims.small_force_numbers(camp, more)),
            "campaign_cost_numbers.tex": claims.COST_NUMBERS.text(claims.campaign_cost(camp.records)[1]),
            "drift_numbers.tex": claims.DRIFT_NUMBERS.text(claims.drift_numbers(camp.main, drift))}
    for name, text in real.items():
        assert macro_names(text) == macro_names(claims.PLACEHOLDERS[name]), name
        assert text != claims.PLACEHOLDERS[name], name
    # the tables have placeholders too
    assert {n for n in claims.PLACEHOLDERS if "numbers" not in n} == {
        "fits_table.tex", "small_force_budget.tex", "campaign_cost.tex", "error_check.tex", "drift_table.tex"}


def test_booktabs_and_hline_table():
    assert latex.booktabs("ll", "a & b", ["1 & 2\\\\"]) == (
        "\\begin{tabular}{ll}\\toprule\na & b\\\\ \\midrule\n1 & 2\\\\\n\\bottomrule\\end{tabular}\n")
    assert latex.hline_table("l", "h \\\\", ["r \\\\"], ["f \\\\"]) == (
        "\\begin{tabular}{l}\n\\hline\nh \\\\\n\\hline\nr \\\\\n\\hline\nf \\\\\n\\hline\n\\end{tabular}\n")
    assert latex.hline_table("l", "h", []).count("\\hline") == 3


@pytest.mark.parametrize("x, text", [(1.2345e5, "$1.2\\times10^{5}$"), (1234.0, "$1.2\\times10^{3}$"),
                                     (1.5e-5, "$1.5\\times10^{-5}$"), (1.5e-4, "0.00015"), (0.5, "0.5"),
                                     (123.4, "123")])
def test_sci_math(x, text):
    assert latex.sci_math(x) == text


def test_sci_sig_value_error():
    assert latex.sci(0.000123) == "1.2\\times10^{-4}"
    assert latex.sci(12345, 3) == "1.23\\times10^{4}"
    assert latex.sig(float("nan")) == "--"
    assert latex.sig(12345.6, 3) == "12346"
    assert latex.sig(0.012345, 2) == "0.012"
    assert latex.value_error(1234.5, 12.3) == "1234$\\pm$12"
    assert latex.value_error(12.345, 0.123) == "12.3$\\pm$0.12"
    assert latex.tt("small_box") == "\\texttt{small\\_box}"


def test_measured_gives_the_value_to_the_errors_second_digit():
    from microrheology.report import latex

    assert latex.measured(107.25, 0.38) == "107.25$\\pm$0.38"
    assert latex.measured(107.6, 2.3) == "107.6$\\pm$2.3"
    assert latex.measured(1234.0, 56.0) == "1234$\\pm$56"
    assert latex.measured(3.0, float("nan")) == "3"
