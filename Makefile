# The two commands of the README. Both install what is missing first.
.PHONY: deps reproduce test test-slurm lint bench

deps:
	@bash scripts/deps.sh

# The main job: the quick reproduction of every experiment (default scenarios).
reproduce: deps
	cargo run --release -- reproduce --quick

# The test suite: formatting, lints, and every test of the workspace.
test: deps
	cargo fmt --all -- --check
	cargo clippy --workspace --all-targets -- -D warnings
	cargo test --workspace

# A real Slurm run of docs/running.md's job array: a one-node cluster on this
# machine (as root; installs slurm-wlm and munge where missing), 3 shards of
# the quick CPG search, a SIGKILL and requeue, the merge, a byte comparison.
test-slurm: deps
	bash scripts/slurm-smoke.sh

# Benchmarks that print ratios (Rust/C, NEPSO/PSO, 2 workers/1 worker).
bench: deps
	cargo bench --workspace
