# The two commands of the README. Both install what is missing first.
.PHONY: deps reproduce test lint bench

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

# Benchmarks that print ratios (Rust/C, NEPSO/PSO, 2 workers/1 worker).
bench: deps
	cargo bench --workspace
