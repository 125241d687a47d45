# The two commands of the README: `make demo` and `make test`. Both do the set-up first.
PY := .venv/bin/python
OUT ?= out

.PHONY: setup demo test lint typecheck pytest generated bench clean

setup:
	@scripts/setup.sh

demo: setup
	$(PY) -m resolver_circuits demo -o $(OUT)

lint: setup
	.venv/bin/ruff check resolver_circuits tests benchmarks scripts
	.venv/bin/ruff format --check resolver_circuits tests benchmarks scripts

typecheck: setup
	.venv/bin/mypy

pytest: setup
	$(PY) -m pytest -q

test: lint typecheck pytest

generated: setup
	$(PY) scripts/update_generated.py

bench: setup
	$(PY) benchmarks/bench_tensions.py
	$(PY) benchmarks/bench_validation.py

clean:
	rm -rf $(OUT) .pytest_cache .mypy_cache .ruff_cache
