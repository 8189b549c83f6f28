# The two commands of the README. Both install what is missing first.
.PHONY: deps reproduce test test-slurm lint bench pytest python extra bench-python bbob-quick bbob-estimate bbob soak

# The Python bindings (python/) are tested in this venv; the extension is
# built by maturin into cargo's own target dir, so the library is compiled
# once for both.
VENV := .venv-test
PY := $(VENV)/bin/python
export CARGO_TARGET_DIR := $(CURDIR)/target

deps:
	@bash scripts/deps.sh

# The main job: the quick reproduction of every experiment (default scenarios).
reproduce: deps
	cargo run --release -- reproduce --quick

# The test suite: formatting, lints (both feature sets), the API docs
# without a warning, every test of the workspace, the optimiser floor alone
# (no ODE), the Python package's tests, and a real one-node Slurm run of the
# documented job array. One profile for all of it (`ci`, Cargo.toml: the
# lints, the tests, the Python extension and the Slurm binary share the
# dependencies' builds, the proc macros among them; each feature set's lint
# runs right before its tests); each step's wall time goes to
# target/step-times.txt.
T := bash scripts/timed.sh
test: deps
	@rm -f target/step-times.txt
	$(T) fmt cargo fmt --all -- --check
	$(T) clippy cargo clippy --profile ci --workspace --all-targets -- -D warnings
	$(T) doc env RUSTDOCFLAGS="-D warnings" cargo doc --profile ci --no-deps --workspace --quiet
	$(T) tests cargo test --profile ci -p nepso -p ode-sys
	$(T) clippy-optimiser cargo clippy --profile ci --no-default-features --all-targets -- -D warnings
	$(T) tests-optimiser cargo test --profile ci --no-default-features --lib --test all
	$(T) pytest env NEPSO_BIN=target/ci/nepso MATURIN_PROFILE="--profile ci" $(MAKE) --no-print-directory pytest
	$(T) slurm env NEPSO_BIN=target/ci/nepso bash scripts/slurm-smoke.sh
	@echo "step times (s):" && cat target/step-times.txt

# The venv: maturin, numpy, pytest and cma (pycma, pure Python: the test
# of examples/python/pycma_biped.py) from PyPI.
$(VENV)/.ready: python/pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q "maturin>=1.5,<2" numpy pytest cma
	touch $@

# Build the extension and install it into the venv (release; MATURIN_PROFILE=
# builds the dev profile instead: same numbers, it was not faster to build
# from scratch here, 8 min 10 s against 7 min 35 s on the loaded machine).
MATURIN_PROFILE ?= --release
python: $(VENV)/.ready
	rm -f target/wheels/nepso-*.whl
	$(VENV)/bin/maturin build $(MATURIN_PROFILE) --quiet -m python/Cargo.toml -o target/wheels -i $(PY)
	$(PY) -m pip install -q --force-reinstall --no-deps target/wheels/nepso-*.whl

# The Python tests (the CLI-equality tests run the nepso binary NEPSO_BIN,
# default target/release/nepso).
pytest: python
	$(PY) -m pytest -q -m "not slow" python/tests

# The Slurm run alone (also the last step of `make test`): a one-node
# cluster on this machine (as root; installs slurm-wlm and munge where
# missing), 3 shards of the quick CPG search, a SIGKILL and requeue, the
# merge, a byte comparison. Builds the release binary it runs.
test-slurm: deps
	bash scripts/slurm-smoke.sh

# Benchmarks that print ratios (Rust/C, NEPSO/PSO, 2 workers/1 worker).
bench: deps
	cargo bench --workspace

# The soak (not a CI step): SOAK_EVALS biped evaluations (uniform random
# candidates, the default robot, 10 s episodes, one thread) through the
# sandbox's persistent workers, from Rust (examples/soak.rs) and from Python
# (examples/python/soak.py). Each prints the parent's and the workers' RSS at
# 0, 1 %, 10 % and 100 % of the evaluations and the count of non-finite
# fitness values, and fails if either memory moves by more than 5 MB from
# 10 % on or a value is not finite. 10^5 took 2.1 min (Rust) and 2.4 min
# (Python) on this 2-core machine, 4.5 min in all with the builds done.
SOAK_EVALS ?= 100000
soak: deps python
	cargo build --release --example soak
	nice -n 10 target/release/examples/soak --evals $(SOAK_EVALS)
	nice -n 10 $(PY) examples/python/soak.py --evals $(SOAK_EVALS)

# Extras for the comparisons (not needed by the tests): pyswarms, nevergrad,
# pycma, COCO (cocoex, cocopp), in their own venv with the package.
EXTRA := .venv-bbob
$(EXTRA)/.ready:
	python3 -m venv $(EXTRA)
	$(EXTRA)/bin/pip install -q numpy six matplotlib pytest cma coco-experiment cocopp nevergrad pyswarms
	touch $@

extra: python $(EXTRA)/.ready
	$(EXTRA)/bin/pip install -q --force-reinstall --no-deps target/wheels/nepso-*.whl

# Python / Rust per-run time and pyswarms / nepso (prints ratios).
bench-python: extra
	cargo bench --bench optimisers --no-run
	nice -n 15 $(EXTRA)/bin/python examples/python/bench.py \
	  --rust $$(ls -t target/release/deps/optimisers-* | grep -v '\.d$$' | head -1)

# BBOB through COCO: quick mode (4 functions, 2 instances, dims 2 and 5) and
# the full experiment in one go -> results/bbob/ (every method at 200 D,
# our methods and CMA-ES at 1000 D, two processes at the study's priority;
# `make bbob-estimate` times a fifteenth of it first; BBOB_ARGS=--resume
# continues a stopped run). What it cost here: results/bbob/README.md.
BBOB_ARGS ?=
bbob-quick: extra
	nice -n 15 $(EXTRA)/bin/python examples/python/bbob.py --quick --out target/bbob-quick --work target/bbob-quick-work

bbob-estimate: extra
	nice -n 19 $(EXTRA)/bin/python examples/python/bbob.py --estimate --jobs 2 --work target/bbob-estimate

bbob: extra
	nice -n 19 $(EXTRA)/bin/python examples/python/bbob.py --jobs 2 $(BBOB_ARGS)
