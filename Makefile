# The two commands of the README: `make demo` and `make test`. Both do the set-up first.
PY := .venv/bin/python
OUT ?= out

.PHONY: setup demo test lint typecheck pytest netlists bench clean

setup:
	@scripts/setup.sh

demo: setup
	$(PY) -m resolver_circuits demo -o $(OUT)

lint: setup
	.venv/bin/ruff check resolver_circuits tests benchmarks
	.venv/bin/ruff format --check resolver_circuits tests benchmarks

typecheck: setup
	.venv/bin/mypy

pytest: setup
	$(PY) -m pytest -q

test: lint typecheck pytest

bench: setup
	$(PY) benchmarks/bench_tensions.py

clean:
	rm -rf $(OUT) .pytest_cache .mypy_cache .ruff_cache
