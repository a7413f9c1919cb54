# symsusp — common tasks. `make help` lists them.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
PIP    := $(VENV)/bin/pip
OUT    ?= report

.DEFAULT_GOAL := help
.PHONY: help install derive check-generated test test-fast test-derivation lint bench report latex docs doctest clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-16s %s\n", $$1, $$2}'

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q -e '.[test]'
	touch $@

install: $(VENV)/.installed  ## create .venv and install symsusp with SymPy and pytest

derive: install  ## derive every result with SymPy and write generated/ (deterministic)
	$(PY) -m derivations

check-generated: install  ## fail if generated/ differs from a fresh derivation
	$(PY) -m derivations --check

# Two workers; tests/conftest.py groups the tests into units (a file, so that module
# fixtures such as a Dask cluster are built once; the two report files, which share one
# report build; or single slow tests) and hands them out longest first.
XDIST := -n 2 --dist loadgroup --no-loadscope-reorder

test: install  ## run the test suite on 2 workers, ≤ 2 min (the re-derivation is check-generated's job)
	$(PY) -m pytest $(XDIST) -m "not derivation"

test-fast: install  ## quick inner loop (≤ 45 s): stop at the first failure; no slow (report, campaign, reference-heavy) or derivation tests
	$(PY) -m pytest $(XDIST) -x -m "not derivation and not slow" --ignore=tests/test_docs.py

test-derivation: install  ## re-derive every module under a fixed hash seed (determinism test)
	$(PY) -m pytest -m derivation

bench: install  ## run the benchmarks and write bench/results.json
	$(PY) -m bench

report: install  ## reproduce the thesis on the default rig into $(OUT)/ (index.html)
	$(VENV)/bin/symsusp reproduce --out $(OUT)

latex: install  ## write the derivations as one LaTeX document into $(OUT)/latex/ (+ PDF if pdflatex exists)
	$(VENV)/bin/symsusp latex --out $(OUT)/latex
	@if command -v pdflatex >/dev/null; then \
	  cd $(OUT)/latex && for pass in 1 2; do \
	    pdflatex -interaction=nonstopmode -halt-on-error symsusp-derivations.tex >/dev/null \
	      || { tail -n 30 symsusp-derivations.log; exit 1; }; done; \
	  cd $(CURDIR) && $(PY) -c "from symsusp.report.latex import check_log; check_log('$(OUT)/latex/symsusp-derivations.log')" \
	  && echo "wrote $(OUT)/latex/symsusp-derivations.pdf (no overfull box wider than 5 pt)"; \
	else echo "pdflatex not found: wrote the .tex only"; fi

$(VENV)/.docs-installed: $(VENV)/.installed
	$(PIP) install -q -e '.[test,docs]'
	touch $@

docs: $(VENV)/.docs-installed  ## build the documentation site into docs/_build/html (warnings are errors)
	$(PY) -m sphinx -b html -W --keep-going -q docs docs/_build/html
	@echo "wrote docs/_build/html/index.html"

doctest: install  ## run the docstring examples of src/symsusp
	$(PY) -m pytest --doctest-modules src/symsusp -q -p no:cacheprovider

lint: install  ## ruff check (pycodestyle + pyflakes, configured in pyproject.toml)
	$(PY) -m ruff check .

clean:  ## remove the virtual environment and outputs
	rm -rf $(VENV) $(OUT) .pytest_cache docs/_build
