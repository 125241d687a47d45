# The two commands of the README: `make demo` and `make test`. Both do the set-up first.
PY := .venv/bin/python
OUT ?= out

.PHONY: setup demo test lint typecheck pytest lint-checks type-checks tests generated bench clean

setup:
	@scripts/setup.sh

demo: setup
	$(PY) -m resolver_circuits demo -o $(OUT)

lint: setup
	@$(MAKE) --no-print-directory lint-checks

typecheck: setup
	@$(MAKE) --no-print-directory type-checks

pytest: setup
	@$(MAKE) --no-print-directory tests

# The three checks at once, each printing its output when it ends: mypy is one process, so
# while it runs pytest's two workers (xdist) share the machine with it instead of waiting.
test: setup
	@$(MAKE) --no-print-directory -j 3 --output-sync=target lint-checks type-checks tests

lint-checks:
	.venv/bin/ruff check resolver_circuits tests benchmarks scripts
	.venv/bin/ruff format --check resolver_circuits tests benchmarks scripts

type-checks:
	.venv/bin/mypy

tests:
	$(PY) -m pytest -q

generated: setup
	$(PY) scripts/update_generated.py

bench: setup
	$(PY) benchmarks/bench_tensions.py
	$(PY) benchmarks/bench_validation.py

clean:
	rm -rf $(OUT) .pytest_cache .mypy_cache .ruff_cache
