"""Shared helpers: the repository root and the `nepso` command-line binary.

The CLI-equality tests run the binary that `cargo` built. `make test` points
NEPSO_BIN at the one `cargo test` has just built (target/debug/nepso; the
numbers do not depend on the profile: Rust does not reorder float
arithmetic); without NEPSO_BIN the release binary is used.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def nepso_bin() -> pathlib.Path:
    env = os.environ.get("NEPSO_BIN")
    path = pathlib.Path(env) if env else ROOT / "target" / "release" / "nepso"
    if not path.is_absolute():
        path = ROOT / path
    if not path.exists():
        pytest.fail(
            f"the nepso binary {path} does not exist: build it (cargo build --release) "
            "or set NEPSO_BIN"
        )
    return path


def run_cli(*args: str) -> str:
    out = subprocess.run(
        [str(nepso_bin()), *args], capture_output=True, text=True, cwd=ROOT, timeout=600
    )
    assert out.returncode == 0, f"nepso {' '.join(args)} failed:\n{out.stdout}\n{out.stderr}"
    return out.stdout


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: longer runs (BBOB quick mode), not in make test")
