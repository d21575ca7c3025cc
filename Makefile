# The two commands (see README.md):
#   make book   sets up .venv and builds the book into _build/html (every notebook executed)
#   make test   sets up .venv and runs the unit tests plus nbval on every notebook
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

# The data (never committed) are read from WALKLIB_DATA_DIR; beside a checkout with ../shared
# (these machines, CI) it defaults to that copy, and is made absolute so notebooks find it too.
ifeq ($(origin WALKLIB_DATA_DIR), undefined)
WALKLIB_DATA_DIR := $(wildcard ../shared/data/uneventerrainexperiment)
endif
ifneq ($(WALKLIB_DATA_DIR),)
export WALKLIB_DATA_DIR := $(abspath $(WALKLIB_DATA_DIR))
endif
export MPLBACKEND ?= Agg

.PHONY: book test bench clean

$(STAMP): requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $(STAMP)

book: $(STAMP)
	$(BIN)/jupyter-book build . --warningiserror --nitpick --keep-going

test: $(STAMP)
	$(BIN)/python -m pytest -n 2 --dist loadfile

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_plan.py
	$(BIN)/python benchmarks/bench_sweep.py
	$(BIN)/python benchmarks/bench_scaling.py

clean:
	rm -rf _build $(VENV)
