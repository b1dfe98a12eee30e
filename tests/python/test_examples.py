"""The example scripts of docs/examples run, on reduced cases (docs/python.md)."""
import os
import subprocess
import sys


def test_calibrate_with_scipy_runs(source, tmp_path):
    out = tmp_path / "scipy"
    done = subprocess.run([sys.executable, source / "docs/examples/calibrate_with_scipy.py",
                           "--max-nfev", "1", "--out", out], capture_output=True, text=True,
                          env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    rows = [line for line in (out / "evaluations.csv").read_text().splitlines()
            if line and not line.startswith("#")]
    assert len(rows) == 1 + 3  # header; the start and its two finite differences
    assert all(",ok," in r for r in rows[1:])
    assert "best point: bonds.shear_strength" in done.stdout
