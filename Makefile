# Two entry points (see README.md): `make demo` runs the main job, `make test` runs the tests.
# Each creates .venv on first use and installs the package with its extras.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: demo smoke test docs lint mutation install-check clean

# --no-compile: pip leaves bytecode to the first import of each module, which compiles only what
# is used; the set-up took 107-113 s with it and 193-210 s without (benchmarks/setup_time.sh,
# experiments/results/setup-time.txt).
$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --no-compile -c constraints.txt torch==2.13.0
	$(PY) -m pip install --quiet --no-compile -c constraints.txt -e '.[dev,zoo,bench,ray,standard,docs]'
	touch $(STAMP)

# The main job: the benchmark harness's quick suite; leaves results/quick/report.md.
demo: $(STAMP)
	$(PY) -m benchmarks.harness --suite quick --results results/quick

# A one-minute look: reference scores and CAI learning two tasks.
smoke: $(STAMP)
	$(PY) -m benchmarks.demo

test: $(STAMP)
	$(VENV)/bin/lint-imports
	$(VENV)/bin/mkdocs build --strict --site-dir $$(mktemp -d)
	$(PY) -m pytest -q --durations=15
	$(VENV)/bin/ruff check .

# Every extra installs what its commands import: the wheel into a fresh venv per extra (.ci/install_check.py).
install-check: $(STAMP)
	$(PY) .ci/install_check.py

# The documentation site, built into site/ (strict: a warning or a broken link fails the build).
docs: $(STAMP)
	$(VENV)/bin/mkdocs build --strict

# Mutation testing of the learning rules (mutmut; configuration in pyproject.toml). Slow: not part of `make test`.
mutation: $(STAMP)
	$(VENV)/bin/mutmut run
	$(VENV)/bin/mutmut results

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

clean:
	rm -rf $(VENV) build site *.egg-info
