"""The BBOB script's quick mode end to end (slow: `make bbob-quick` or
`pytest -m slow`); skipped where COCO is not installed."""

import pathlib
import subprocess
import sys

import pytest

from conftest import ROOT


@pytest.mark.slow
def test_bbob_quick(tmp_path):
    pytest.importorskip("cocoex")
    pytest.importorskip("cocopp")
    out = tmp_path / "out"
    subprocess.run(
        [sys.executable, str(ROOT / "examples/python/bbob.py"), "--quick",
         "--methods", "NEPSO-paper-fit,PSOVariant3-literal", "--out", str(out), "--work", str(tmp_path / "work")],
        check=True, timeout=1800,
    )
    rows = (out / "summary.csv").read_text().splitlines()
    assert rows[0] == "method,profile,budget_per_dimension,dimension,evaluations_per_dimension,fraction_solved"
    assert {r.split(",")[1] for r in rows[1:]} == {"paper-fit", "literal"}
    fractions = [float(r.split(",")[5]) for r in rows[1:]]
    assert len(fractions) == 2 * 2 * 8 and all(0.0 <= f <= 1.0 for f in fractions)
    assert max(fractions) > 0.0
    assert sorted(p.name for p in (out / "figures" / "200D-budget").iterdir()) == [
        "pprldmany_02D_noiselessall.svg", "pprldmany_05D_noiselessall.svg"]
