# symsusp — common tasks. `make help` lists them.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
PIP    := $(VENV)/bin/pip
OUT    ?= report
# Exact versions of every package the venvs install (all extras; the build backend is left
# to pyproject.toml), for CPython 3.11 on Linux; `make lock` writes it anew from the newest
# versions pyproject.toml allows.
LOCK   := requirements.lock

.DEFAULT_GOAL := help
.PHONY: help install lock derive check-generated test test-latest test-fast test-derivation lint bench report latex docs doctest clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-16s %s\n", $$1, $$2}'

$(VENV)/.installed: pyproject.toml $(LOCK)
	$(PYTHON) -m venv $(VENV)
	$(PIP) install -q -c $(LOCK) --upgrade pip
	$(PIP) install -q -c $(LOCK) -e '.[test,jit]'
	touch $@

install: $(VENV)/.installed  ## create .venv and install symsusp with SymPy, pytest and numba, versions from requirements.lock

LOCK_VENV := /tmp/symsusp-lock-venv
lock:  ## write requirements.lock anew: the newest versions pyproject.toml allows (all extras), resolved in a fresh venv
	rm -rf $(LOCK_VENV)
	$(PYTHON) -m venv $(LOCK_VENV)
	$(LOCK_VENV)/bin/pip install -q --upgrade pip
	$(LOCK_VENV)/bin/pip install -q '.[test,docs,jit]'
	{ echo "# Exact versions for make install, make docs and CI (CPython 3.11, Linux)."; \
	  echo "# Written by 'make lock' (the newest versions pyproject.toml allows); do not edit."; \
	  $(LOCK_VENV)/bin/pip freeze --all --exclude symsusp --exclude setuptools --exclude wheel; } > $(LOCK).tmp
	mv $(LOCK).tmp $(LOCK)
	rm -rf $(LOCK_VENV)
	@echo "wrote $(LOCK) ($$(grep -c '==' $(LOCK)) packages)"

derive: install  ## derive every result with SymPy and write generated/ (deterministic)
	$(PY) -m derivations

check-generated: install  ## fail if generated/ differs from a fresh derivation
	$(PY) -m derivations --check

# Two workers; tests/conftest.py groups the tests into units (a file, so that module
# fixtures such as a Dask cluster are built once; the two report files, which share one
# report build; or single slow tests) and hands them out longest first.
XDIST := -n 2 --dist loadgroup --no-loadscope-reorder

# PIP_CONSTRAINT: what the tests install themselves (tests/test_wheel.py) takes the lock too.
test: install  ## run the test suite on 2 workers, ≤ 2 min (the re-derivation is check-generated's job)
	PIP_CONSTRAINT=$(CURDIR)/$(LOCK) $(PY) -m pytest $(XDIST) -m "not derivation"

# A venv of its own, made anew on every run: what a user who installs today gets. Without
# the jit extra, so the suite also runs on the NumPy back end alone (no numba installed).
LATEST := .venv-latest
test-latest:  ## the test suite against the newest versions pyproject.toml allows, without numba (no lock; fresh .venv-latest)
	rm -rf $(LATEST)
	$(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/pip install -q --upgrade pip
	$(LATEST)/bin/pip install -q --upgrade --upgrade-strategy eager -e '.[test,docs]'
	@$(LATEST)/bin/python -c "import numpy, scipy, sympy; print('newest allowed: numpy', numpy.__version__, '· scipy', scipy.__version__, '· sympy', sympy.__version__)"
	$(LATEST)/bin/python -m pytest $(XDIST) -m "not derivation"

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
	$(PIP) install -q -c $(LOCK) -e '.[test,docs]'
	touch $@

docs: $(VENV)/.docs-installed  ## build the documentation site into docs/_build/html (warnings are errors)
	$(PY) -m sphinx -b html -W --keep-going -q docs docs/_build/html
	@echo "wrote docs/_build/html/index.html"

doctest: install  ## run the docstring examples of src/symsusp
	$(PY) -m pytest --doctest-modules src/symsusp -q -p no:cacheprovider

lint: install  ## ruff check (pycodestyle + pyflakes, configured in pyproject.toml)
	$(PY) -m ruff check .

clean:  ## remove the virtual environment and outputs
	rm -rf $(VENV) $(LATEST) $(OUT) .pytest_cache docs/_build
