# Brake squeal test bench workspace. `make test` sets everything up and runs lint and tests.
SHELL := /bin/bash
RUN := source scripts/env.sh &&
# Coverage of src/ by the tests (in-process code; nodes run as processes are not counted), never to fall below:
COV_FLOOR := 82

.PHONY: setup test lint pytest demo bench clean

setup:
	@scripts/setup.sh

lint: setup
	@$(RUN) ruff check src test bench conftest.py
	@$(RUN) ruff format --check src test bench conftest.py
	@$(RUN) mypy

pytest: setup
	@$(RUN) python -m pytest --cov --cov-report=term --cov-fail-under=$(COV_FLOOR)

test: lint pytest

demo: setup
	@scripts/brake-bench demo

bench: setup
	@$(RUN) python bench/run_all.py

clean:
	rm -rf build install log .venv
