# The README's two commands: `make paper` and `make test`.
# Everything runs inside .venv, created from environment.txt on first use.
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
# pip warns about each optional local index folder that is absent; that noise is filtered
PIPQ := 2>&1 | { grep -v 'is ignored: it is neither a file nor a directory' || true; }
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
VENV_STAMP := $(VENV)/.installed
export MPLBACKEND := Agg
export PYTHONHASHSEED := 0

.PHONY: all paper figures tex test validate bench data data-status clean purge-simulation-data help venv

help:
	@echo "make paper     - set up, run the notebooks under analysis/, build paper/main.pdf and paper/reproduction.pdf"
	@echo "make test      - lint (ruff) and run the fast test suite (pytest, excludes tests marked slow)"
	@echo "make validate  - run the long validation tests (pytest -m slow)"
	@echo "make bench     - print the benchmarks (benchmarks/*.py)"
	@echo "make data      - run the simulation campaign into data/campaign/ (hours; QUICK=1: minutes, into data/quick/;"
	@echo "                 SCHEDULER=tls://HEAD:8786 runs it on a Dask cluster, README; SWEEPS=\"friction finite_size\" only those)"
	@echo "make data-status - runs cached and left, CPU hours spent and still needed, per sweep and state point"
	@echo "make clean     - remove build output (never touches data/)"
	@echo "make purge-simulation-data - delete cached simulation data, after asking"

all: test paper

venv: $(VENV_STAMP)

$(VENV_STAMP): environment.txt pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -r environment.txt $(PIPQ)
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e . $(PIPQ)
	@touch $@

tex:
	@bash tools/ensure_tex.sh

# fails on placeholder figures unless PLACEHOLDERS=ok (a draft build), see tools/run_notebooks.py
figures: $(VENV_STAMP)
	$(PY) tools/run_notebooks.py

paper: $(VENV_STAMP) tex figures
	cd paper && latexmk -pdf -bibtex -interaction=nonstopmode -halt-on-error -quiet main.tex reproduction.tex
	$(PY) tools/check_latex_log.py paper/main.log paper/reproduction.log
	@echo "paper: paper/main.pdf paper/reproduction.pdf"

# The linter first (ruff, configured in pyproject.toml), then pytest; pytest exits 5 when it
# collected no test: that is a broken suite, not a pass.
test: $(VENV_STAMP)
	$(VENV)/bin/ruff check src tests analysis tools
	@$(PY) -m pytest -q; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: pytest collected no tests" >&2; exit 1; fi; exit $$rc

validate: $(VENV_STAMP)
	$(PY) -m pytest -q -m slow -o addopts=""

bench: $(VENV_STAMP)
	@for b in benchmarks/*.py; do echo "== $$b"; $(PY) $$b || exit 1; done

# The simulation campaign (never started by `make paper`). QUICK=1: reduced version into data/quick/.
data: $(VENV_STAMP)
	$(PY) -m microrheology campaign $(if $(QUICK),--quick) $(if $(SCHEDULER),--scheduler $(SCHEDULER)) \
		$(foreach s,$(SWEEPS),--sweep $(s))

# What the campaign has cached and what is left (runs nothing).
data-status: $(VENV_STAMP)
	$(PY) -m microrheology campaign --status $(if $(QUICK),--quick)

clean:
	rm -rf build
	cd paper && latexmk -C -quiet main.tex reproduction.tex 2>/dev/null || true
	rm -f paper/figures/*.pdf paper/generated/*.tex paper/*Notes.bib
	find . -name __pycache__ -type d -prune -not -path './$(VENV)/*' -exec rm -rf {} +

# Deletes cached simulation data (committed results under data/ and the quick cache).
purge-simulation-data:
	@echo "This deletes cached simulation data under data/ (hours of computation)."
	@read -r -p "Type 'yes' to delete: " ans; [ "$$ans" = yes ] || { echo "aborted"; exit 1; }
	rm -rf data/quick data/campaign data/calibration
