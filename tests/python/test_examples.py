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


def test_sandbox_analysis_runs(source, tmp_path):
    out = tmp_path / "sandbox"
    done = subprocess.run([sys.executable, source / "docs/examples/sandbox_analysis.py", "--out", out],
                          capture_output=True, text=True, env=dict(os.environ), cwd=source)
    assert done.returncode == 0, done.stderr
    assert (out / "sandbox_analysis.png").stat().st_size > 50_000
    # The printed wedge is the one of the run's own wedge.csv (km).
    last = (out / "analysis" / "wedge.csv").read_text().splitlines()[-1].split(",")
    assert f"last snapshot: height {float(last[8]):.3f} km, width {float(last[9]):.3f} km" in done.stdout
    # --analyze-only draws the same run again without running it.
    again = subprocess.run([sys.executable, source / "docs/examples/sandbox_analysis.py", "--out", out,
                            "--analyze-only"], capture_output=True, text=True, env=dict(os.environ), cwd=source)
    assert again.returncode == 0, again.stderr
    assert "run:" not in again.stdout and "last snapshot: height" in again.stdout
