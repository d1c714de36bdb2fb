# Set-up is part of every target: each creates .venv if it is missing and
# installs the project into it (editable), with the extras it needs.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: tables test lint bench validate clean-venv

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[dev,dask,plot]"
	touch $(STAMP)

## tables: rebuild the shipped tables in tables/ and check them against tables/MANIFEST.json
tables: $(STAMP)
	$(VENV)/bin/houbolt-tables build-shipped

## test: run the test suite
test: $(STAMP)
	$(PY) -m pytest

## lint: ruff, lint and format check
lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

## validate: regenerate docs/validation.md and its figures from the code (a few minutes)
validate: $(STAMP)
	PYTHONPATH=tests $(PY) docs/validate.py  # the independent references: tests/references/

## bench: speed and size benchmarks (a few minutes), written to bench/results.json
bench: $(STAMP)
	$(PY) bench/run.py --full

clean-venv:
	rm -rf $(VENV)
