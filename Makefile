# Two commands do all set-up on a fresh machine with Python 3.11:
#   make demo   -- modes and forced response of the thesis benchmark gearbox (out/benchmark)
#   make test   -- the test suite
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test test-fast lint lint-ruff typecheck bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/geardyn modes examples/draca2006/benchmark.toml --count 10
	$(VENV)/bin/geardyn run examples/draca2006/benchmark.toml -o out/benchmark

# the tests on up to four worker processes (pytest-xdist; one per core), each test
# module on one worker so that its module-scoped set-up (a 3D run) is done once
XDIST := -n auto --maxprocesses=4 --dist loadscope

test: $(STAMP)
	$(PY) -m pytest -q $(XDIST)

test-fast: $(STAMP)
	$(PY) -m pytest -q $(XDIST) -m "not slow"

# lint: ruff and mypy, each failing on a finding (CI runs it before the tests)
lint: lint-ruff typecheck

lint-ruff: $(STAMP)
	$(VENV)/bin/ruff check src tests benchmarks examples

typecheck: $(STAMP)
	$(VENV)/bin/mypy src/geardyn

bench: $(STAMP)
	$(PY) benchmarks/modal.py

clean:
	rm -rf $(VENV) build src/*.egg-info
