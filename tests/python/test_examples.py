"""The examples run: examples/figure5.py writes its PNG, the toy trainer prints its k choices."""

import os
import subprocess
import sys

import pytest


def run(repo, script, *args):
    done = subprocess.run([sys.executable, str(repo / "examples" / script), *args], capture_output=True, text=True,
                          env=os.environ, check=False, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_figure5_writes_a_png(repo, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "figure5.png"
    assert run(repo, "figure5.py", "--out", str(out)).strip() == f"wrote {out}"
    data = out.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 50_000


def test_the_toy_trainer_chooses_k_every_epoch(repo):
    lines = run(repo, "choose_k_in_a_python_trainer.py", "--epochs", "4", "--seed", "1").splitlines()
    rows = [line.split() for line in lines[2:6]]
    assert [int(r[0]) for r in rows] == [0, 1, 2, 3]
    for row in rows:
        eps_pi, k_theorem3, k_depth = float(row[3]), int(row[9]), int(row[10])
        assert 0.0 <= eps_pi <= 1.0 and 1 <= k_theorem3 <= 10 and 1 <= k_depth <= 10
    assert lines[-1].startswith("d eps_m'/d eps_pi = ")
