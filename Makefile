# sparkd: `make demo` runs the main job on the embedded default, `make test` runs the checks.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
STRICT := sparkd/wire sparkd/bus sparkd/clock.py sparkd/config.py sparkd/api clients/python/sparkd_client/wire

.PHONY: venv demo test lint typecheck pytest clean

$(STAMP): pyproject.toml clients/python/pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q torch==2.13.0
	$(BIN)/pip install -q -e clients/python
	$(BIN)/pip install -q -e '.[dev,hf,cluster]'
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m sparkd.demo

lint: $(STAMP)
	$(BIN)/ruff format --check sparkd clients tests benchmarks
	$(BIN)/ruff check sparkd clients tests benchmarks

typecheck: $(STAMP)
	$(BIN)/mypy --strict $(STRICT)

pytest: $(STAMP)
	$(BIN)/python -m pytest

test: lint typecheck pytest

clean:
	rm -rf $(VENV) build *.egg-info
