"""The examples run: examples/figure5.py writes its PNG, the toy trainer prints its k choices, the
PyTorch SAC (when torch is installed) repeats itself and writes a log `m3po plot curves` draws."""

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


def test_the_pytorch_sac_repeats_itself_and_its_log_plots(repo, tmp_path):
    pytest.importorskip("torch")
    args = ["--env", "point-mass", "--steps", "300", "--random-steps", "100", "--eval-every", "100",
            "--eval-episodes", "2", "--batch-size", "16", "--hidden", "32"]
    logs = []
    for name in ("a", "b"):
        out = tmp_path / name
        lines = run(repo, "sac_in_pytorch.py", *args, "--out", str(out)).splitlines()
        assert [line.split()[0] for line in lines] == ["100", "200", "300"]
        header, *rows = (out / "progress.csv").read_text().splitlines()
        columns = header.split(",")
        assert columns[:12] == ["samples", "epoch", "return_mean", "return_std", "eps_m", "eps_pi", "eps_m_prime",
                                "slope", "k", "seed", "algo", "env"]
        wall = columns.index("wall_time")
        logs.append([[v for i, v in enumerate(row.split(",")) if i != wall] for row in rows])
        assert "random-steps = 100" in (out / "config.ini").read_text()
    assert logs[0] == logs[1], "the same seed gives the same run"
    assert [row[0] for row in logs[0]] == ["100", "200", "300"] and logs[0][2][columns.index("alpha") - 1] != "nan"
    binary = os.environ.get("M3PO_BINARY", str(repo / "build" / "bin" / "m3po"))
    png = tmp_path / "curves.png"
    done = subprocess.run([binary, "plot", "curves", "--runs", str(tmp_path / "a"), "--out", str(png)],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert "sac-torch,point-mass,300,1," in (tmp_path / "curves.csv").read_text()


def test_the_pytorch_sac_names_a_bad_setting(repo, tmp_path):
    pytest.importorskip("torch")
    done = subprocess.run([sys.executable, str(repo / "examples" / "sac_in_pytorch.py"), "--steps", "10",
                           "--random-steps", "20", "--out", str(tmp_path)], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 2 and "--random-steps must be in [0, --steps], got 20" in done.stderr
    assert not (tmp_path / "progress.csv").exists()
