# `make run` runs the default study, `make test` passes the tests; both from a fresh clone.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test test-fast clean

# --no-compile: Python compiles a module when it is first imported, so installing skips
# byte-compiling every installed file, most never imported (40 s against 12 s here, with
# the wheels cached; bench/HISTORY.md).
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet --no-compile -e '.[test]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/actuopt run --out actuopt-out

# The tests run on every core (pytest-xdist; a module's tests on one worker, so that its
# fixtures are built once, the browser's tests with the sweeps they open); those that
# start a Dask cluster run after them, one at a time.
SERIAL := dask
PARALLEL := -n auto --dist loadscope

test: $(STAMP)
	$(BIN)/python -m pytest -q $(PARALLEL) -m "not ($(SERIAL))"
	$(BIN)/python -m pytest -q -m "$(SERIAL)"

test-fast: $(STAMP)
	$(BIN)/python -m pytest -q $(PARALLEL) -m "not slow and not process and not dask and not browser"

clean:
	rm -rf $(VENV) actuopt-out .pytest_cache
