# ib2c — `make demo` and `make test` bootstrap everything they need.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
JOBS   ?= 2

.PHONY: setup test test-fast demo bench lint clean

setup: $(STAMP)

$(STAMP): pyproject.toml scripts/system-packages.sh
	@bash scripts/system-packages.sh
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	@$(BIN)/python -m pip install --quiet --upgrade pip
	@$(BIN)/python -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

test: setup
	$(BIN)/python -m pytest -n $(JOBS) -p no:cacheprovider

lint: setup
	$(BIN)/ruff check ib2c designer runtime codegen library

demo: setup
	$(BIN)/ib2c check tests/fixtures/turn_and_stop.yaml

bench: setup
	$(BIN)/python bench/bench_cycle.py

clean:
	rm -rf .build out .pytest_cache .hypothesis
