"""scripts/schedule-stats.py, scripts/trace-stats.py and scripts/welch.py, which print the numbers docs/results.md and
docs/estimators.md quote from committed progress.csv and summary.csv files, against values worked out by hand on
small logs written here."""

import csv
import subprocess
import sys


def write_log(path, columns, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        writer.writerows(rows)
    return path


def run(repo, script, *args, ok=True):
    done = subprocess.run([sys.executable, str(repo / "scripts" / script), *map(str, args)],
                          capture_output=True, text=True, check=False, timeout=60)
    assert (done.returncode == 0) == ok, done.stderr
    return done


SCHEDULE = ("samples", "return_mean", "k", "k_reason", "bound", "vacuous")


def test_schedule_stats_counts_the_epochs_past_not_ready(repo, tmp_path):
    log = write_log(tmp_path / "run-a" / "progress.csv", SCHEDULE, [
        (1000, -5.0, 1, "not-ready", "nan", "nan"),
        (2000, 10.0, 1, "not-ready", "nan", "nan"),
        (3000, 40.0, 4, "chosen", 190.5, 0),
        (4000, 30.0, 4, "no-signal", 201.0, 1),
        (5000, 60.0, 6, "chosen", 185.25, 0),
        (6000, 20.0, 4, "chosen", 199.0, 0),
    ])
    out = run(repo, "schedule-stats.py", "--lowest-from", 3500, log).stdout.splitlines()
    # Rows 3k-6k: k 4, 4, 6, 4 -> mean 4.5; C from 185.25 to 201; one vacuous row; returns from
    # 3.5k on: 30, 60, 20.
    assert out == [
        "run-a: 6 epochs, 4 of them not waiting for estimates",
        "  k_reason: chosen 3, no-signal 1",
        "  k: mean 4.50, 4: 3, 6: 1",
        "  C: 185.2-201 over 4 epochs, vacuous in 1",
        "  lowest return from 3500 samples: 20.0",
    ]


def test_schedule_stats_of_a_fixed_schedule_has_no_bound_line(repo, tmp_path):
    log = write_log(tmp_path / "fixed" / "progress.csv", SCHEDULE,
                    [(1000, 1.0, 5, "schedule", "nan", "nan"), (2000, 2.0, 5, "schedule", "nan", "nan")])
    assert run(repo, "schedule-stats.py", log).stdout.splitlines() == [
        "fixed: 2 epochs, 2 of them not waiting for estimates", "  k_reason: schedule 2", "  k: mean 5.00, 5: 2"]


def test_schedule_stats_names_the_file_and_the_missing_columns(repo, tmp_path):
    log = write_log(tmp_path / "progress.csv", ("samples", "k"), [(1000, 1)])
    err = run(repo, "schedule-stats.py", log, ok=False).stderr
    assert f"{log}: no column return_mean, k_reason, bound, vacuous" in err
    assert "No such file" in run(repo, "schedule-stats.py", tmp_path / "absent.csv", ok=False).stderr


def test_trace_stats_prints_each_estimates_table_row(repo, tmp_path):
    columns = ("eps_m", "eps_m_std_error", "eps_m_prime", "eps_m_prime_std_error", "eps_pi", "eps_pi_std_error",
               "eps_pi_tv_mean", "eps_pi_tv_mean_std_error")
    log = write_log(tmp_path / "progress.csv", columns, [
        ("nan", "nan", "nan", "nan", 0.5, 0.01, 0.2, 0.02),
        (0.3, 0.01, 0.5, 0.02, 1.0, 0.01, 0.6, 0.02),
        (0.2, 0.03, 0.9, 0.04, 0.97, 0.01, 0.7, 0.04),
        (0.4, 0.02, 0.04, 0.06, 0.962, 0.01, 0.5, 0.02),
    ])
    rows = run(repo, "trace-stats.py", log).stdout.splitlines()
    # eps_m over 0.3, 0.2, 0.4: mean 0.3, median SE 0.02, moves 0.1 and 0.2 -> 0.15, 0.15 / 0.02 = 7.5.
    assert rows[0] == "| eps_m | 3 | 0.300 | 0.200–0.400 | 0.02 | 0.15 | 7.5 | 3/3 |"
    # eps_m' 0.5, 0.9, 0.04: mean 0.48, SE 0.04, moves 0.4 and 0.86 -> 0.63, ratio 15.75; 0.04 is outside.
    assert rows[1] == "| eps_m_prime | 3 | 0.480 | 0.040–0.900 | 0.04 | 0.63 | 15.8 | 2/3 |"
    # eps_pi 0.5, 1, 0.97, 0.962: mean 0.858, moves 0.5, 0.03, 0.008 -> 0.1793, SE 0.01; only 0.5 is inside.
    assert rows[2] == "| eps_pi | 4 | 0.858 | 0.500–1.000 | 0.01 | 0.18 | 17.9 | 1/4 |"
    # Its mean TV 0.2, 0.6, 0.7, 0.5: mean 0.5, median SE 0.02, moves 0.4, 0.1, 0.2 -> 0.233, ratio 11.7.
    assert rows[3] == "| eps_pi_tv_mean | 4 | 0.500 | 0.200–0.700 | 0.02 | 0.23 | 11.7 | 4/4 |"


SUMMARY = ("env", "algo", "k_schedule", "samples", "n", "final_mean", "final_std", "last10_mean", "last10_std")


def test_welch_compares_each_group_with_the_baseline_of_its_env(repo, tmp_path):
    summary = write_log(tmp_path / "summary.csv", SUMMARY, [
        ("cheetah", "m3po", "fixed:1", 50000, 2, 9.0, 9.0, 0.0, 1.0),
        ("cheetah", "m3po", "fixed:5", 50000, 2, 9.0, 9.0, 2.0, 1.0),
        ("cheetah", "m3po", "bound:kmax=25", 50000, 2, 9.0, 9.0, 1.0, 0.0),
        ("cheetah", "pearl", "none", 50000, 1, 9.0, "nan", 5.0, "nan"),
        ("ant", "m3po", "fixed:1", 50000, 3, 9.0, 9.0, 0.0, 0.0),
        ("ant", "m3po", "fixed:5", 50000, 4, 9.0, 9.0, 1.5, 2.0),
    ])
    out = run(repo, "welch.py", summary, "--algo", "m3po", "--k-schedule", "fixed:1").stdout.splitlines()
    # fixed:5: variances 1/2 + 1/2, SE 1, t 2, df 1 / (1/4 + 1/4) = 2, where Student's t has
    # P(|T| > t) = 1 - t / sqrt(2 + t^2) = 1 - 2 / sqrt(6) = 0.1835.
    # bound: SE sqrt(1/2), t sqrt(2), df (1/2)^2 / (1/4) = 1, the Cauchy law: 1 - 2 atan(sqrt 2) / pi = 0.3918.
    # ant fixed:5: variances 0 and 4/4, SE 1, t 1.5, df 1 / (1/3) = 3, where
    # P(|T| > t) = 1 - (2/pi) (t/sqrt 3 / (1 + t^2/3) + atan(t/sqrt 3)) = 0.2306.
    assert out == [
        "cheetah: last10 against m3po fixed:1 (0.0 +- 1.0, n 2)",
        "  m3po fixed:5: 2.0 +- 1.0, n 2; difference +2.0, standard error 1.0, t 2.00, df 2.00, p 0.184",
        "  m3po bound:kmax=25: 1.0 +- 0.0, n 2; difference +1.0, standard error 0.7, t 1.41, df 1.00, p 0.392",
        "  pearl none: 5.0 +- nan, n 1: no test (a group of one run has no spread)",
        "ant: last10 against m3po fixed:1 (0.0 +- 0.0, n 3)",
        "  m3po fixed:5: 1.5 +- 2.0, n 4; difference +1.5, standard error 1.0, t 1.50, df 3.00, p 0.231",
    ]
    final = run(repo, "welch.py", summary, "--algo", "m3po", "--k-schedule", "fixed:1", "--column", "final").stdout
    # Every final value is 9 with sd 9: difference 0, SE sqrt(81/2 + 81/2) = 9, t 0, p 1.
    assert "  m3po fixed:5: 9.0 +- 9.0, n 2; difference +0.0, standard error 9.0, t 0.00, df 2.00, p 1.000" in final


def test_welch_names_a_missing_baseline_and_missing_columns(repo, tmp_path):
    summary = write_log(tmp_path / "summary.csv", SUMMARY, [("cheetah", "m3po", "fixed:5", 50000, 2, 1, 1, 1, 1)])
    err = run(repo, "welch.py", summary, "--algo", "m3po", "--k-schedule", "fixed:1", ok=False).stderr
    assert f"{summary}: no group algo m3po, k_schedule fixed:1 for env cheetah" in err
    bare = write_log(tmp_path / "bare.csv", ("env", "algo"), [("cheetah", "m3po")])
    err = run(repo, "welch.py", bare, "--algo", "m3po", "--k-schedule", "fixed:1", ok=False).stderr
    assert f"{bare}: no column k_schedule, n, lastN_mean, lastN_std" in err
