"""tools/check_latex_log.py: the build fails on an overfull float and on a generated placeholder in the text."""
import importlib.util

import pytest

from microrheology.paths import REPO_ROOT


@pytest.fixture(scope="module")
def check():
    spec = importlib.util.spec_from_file_location("check_latex_log", REPO_ROOT / "tools" / "check_latex_log.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_log_problems_include_a_float_taller_than_the_page(check):
    log = ("LaTeX Warning: Float too large for page by 216.4pt on input line 12.\n"
           "LaTeX Warning: Reference `fig:x' on page 3 undefined on input line 40.\nOverfull \\hbox (1.0pt too wide)\n")
    assert check.log_problems(log) == ["Reference `fig:x' on page 3 undefined", "Float too large for page by 216.4pt"]
    assert check.log_problems("Overfull \\hbox (1.0pt too wide)\n") == []


def test_placeholders_in_the_text_are_found(check):
    macros = {"Force": "none", "Size": "--", "Hours": "nan", "Missing": "none", "Ok": "250", "Sci": r"2\times10^{5}"}
    text = (r"affordable up to $F_{ex}=\Force$ ($N\approx\Size$, \Hours\ CPU hours); missing: \Missing."
            "\n% a comment: \\Size\n" r"fine: $F=\Ok$, $N=\Sci$, \[x=\Ok\], cost \$\Ok.")
    assert check.placeholder_leaks({"a.tex": text}, macros) == [
        "a.tex: \\Force = 'none' in math mode", "a.tex: \\Hours = 'nan'", "a.tex: \\Size = '--' in math mode"]


def test_generated_macros_are_read_from_newcommand_lines(check, tmp_path):
    (tmp_path / "n.tex").write_text("% c\n\\newcommand{\\A}{1.5}\n\\newcommand{\\B}{up to $F=2$ (x)}\n")
    assert check.generated_macros(tmp_path) == {"A": "1.5", "B": "up to $F=2$ (x)"}


def test_the_paper_prints_no_placeholder(check):
    """On the generated files of this checkout (after the notebooks ran; skipped before)."""
    generated = REPO_ROOT / "paper" / "generated"
    if not any(generated.glob("*.tex")):
        pytest.skip("paper/generated is empty: run the notebooks (make figures)")
    assert check.placeholder_leaks(check.paper_sources(REPO_ROOT / "paper"), check.generated_macros(generated)) == []
