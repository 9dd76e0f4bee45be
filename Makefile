# Lucy: `make demo` and `make test` set up .venv themselves on a fresh clone.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-dev
BENCH_STAMP := $(VENV)/.installed-bench
PACKAGES := common primitives world skills executive

# Headless rendering on the CPU by default; `MUJOCO_GL=osmesa make demo` overrides.
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= $(MUJOCO_GL)

.PHONY: demo test test-slow bench lint format venv clean

venv: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev,ray]"
	touch $(STAMP)

$(BENCH_STAMP): $(STAMP)
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev,ray,bench]"
	touch $(BENCH_STAMP)

DEMO_OUT := out/demo

# The main job: the HSR takes the noodle box from the dining table.
demo: $(STAMP)
	mkdir -p $(DEMO_OUT)
	$(BIN)/lucy run configs/tasks/grasp.yaml --scene dining_table --object noodle_box \
		--seed 1 --rrd $(DEMO_OUT)/noodle_box.rrd --json $(DEMO_OUT)/noodle_box.json \
		--png $(DEMO_OUT)/noodle_box.png
	@echo "view the recording with: $(BIN)/rerun $(DEMO_OUT)/noodle_box.rrd"

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/lint-imports

test: lint
	$(BIN)/pytest -m "not slow or ci_scenario"

test-slow: $(STAMP)
	$(BIN)/pytest -m slow

bench: $(BENCH_STAMP)
	$(BIN)/python -m benchmarks

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

clean:
	rm -rf $(VENV) build *.egg-info .mypy_cache .pytest_cache .ruff_cache
