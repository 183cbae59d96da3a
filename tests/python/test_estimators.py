"""m3po.estimators against closed forms and numpy, repeatability, and bad input.

The estimators have no CLI; their deterministic parts (NLL, KL, the closed-form TV
bounds, least squares) are compared with formulas evaluated here in numpy, and the Monte
Carlo TV with those bounds within its stated standard error.
"""

import math

import numpy as np
import pytest

from m3po import estimators

# Monte Carlo means are checked within this many standard errors: a false failure
# then has probability ~1e-5 per check (normal tails).
SE = 4.5


def tv_1d(mu_p, sd_p, mu_q, sd_q):
    """TV of two 1-D Gaussians by the midpoint rule on a fine grid (about 1e-9 here)."""
    x = np.linspace(-12, 12, 200001)
    dx = x[1] - x[0]
    p = np.exp(-0.5 * ((x - mu_p) / sd_p) ** 2) / (sd_p * math.sqrt(2 * math.pi))
    q = np.exp(-0.5 * ((x - mu_q) / sd_q) ** 2) / (sd_q * math.sqrt(2 * math.pi))
    return 0.5 * np.sum(np.abs(p - q)) * dx


def gaussian_rows(rng, rows, dims, shift):
    mean = rng.normal(0, 1, (rows, dims))
    log_std = rng.uniform(-2.5, -1.5, (rows, dims))
    target = mean + shift * rng.normal(0, 1, (rows, dims))
    return mean, log_std, target


def test_one_dimensional_model_error_matches_quadrature():
    mean, log_std, target = np.array([[0.3], [0.0]]), np.log([[0.2], [0.05]]), np.array([[0.0], [0.1]])
    s = 0.1
    settings = estimators.ModelErrorSettings(resolution=s, mc_samples=4000)
    estimate = estimators.model_error(mean, log_std, target, settings=settings)
    exact = [tv_1d(y, s, m, math.sqrt(math.exp(2 * l) + s * s)) for m, l, y in zip(mean[:, 0], log_std[:, 0],
                                                                                   target[:, 0])]
    # In one dimension the closed-form bounds are exact (docs/estimators.md).
    assert estimate.tv_lower.mean == pytest.approx(np.mean(exact), abs=1e-7)
    assert estimate.tv_upper.mean == pytest.approx(np.mean(exact), abs=1e-7)
    assert abs(estimate.tv.mean - np.mean(exact)) < SE * estimate.tv.std_error + 1e-3


def test_nll_is_the_gaussian_formula():
    rng = np.random.default_rng(0)
    mean, log_std, target = gaussian_rows(rng, 300, 3, 0.2)
    nll = np.sum(0.5 * ((target - mean) / np.exp(log_std)) ** 2 + log_std + 0.5 * math.log(2 * math.pi), axis=1)
    estimate = estimators.model_error(mean, log_std, target)
    assert estimate.nll.n == 300
    assert estimate.nll.mean == pytest.approx(nll.mean(), rel=1e-12)
    assert estimate.nll.max == pytest.approx(nll.max(), rel=1e-12)
    assert estimate.nll.std_error == pytest.approx(nll.std(ddof=1) / math.sqrt(300), rel=1e-9)


def test_the_same_seed_gives_the_same_estimate():
    rng = np.random.default_rng(1)
    rows = gaussian_rows(rng, 200, 2, 0.3)
    a, b, c = (estimators.model_error(*rows, seed=s) for s in (5, 5, 6))
    assert a.tv.mean == b.tv.mean and a.tv.mean != c.tv.mean
    assert a.nll.mean == c.nll.mean  # deterministic


def test_resolution_per_dim_replaces_resolution():
    rng = np.random.default_rng(2)
    rows = gaussian_rows(rng, 50, 2, 0.3)
    one = estimators.ModelErrorSettings(resolution=0.3)
    per_dim = estimators.ModelErrorSettings(resolution=7.0, resolution_per_dim=[0.3, 0.3])
    assert per_dim.resolution_per_dim.tolist() == [0.3, 0.3] and len(one.resolution_per_dim) == 0
    assert (estimators.model_error(*rows, settings=one).tv_lower.mean ==
            estimators.model_error(*rows, settings=per_dim).tv_lower.mean)


def test_settings_default_to_the_cpp_defaults():
    assert repr(estimators.ModelErrorSettings()) == ("ModelErrorSettings(resolution=0.1, "
                                                     "resolution_per_dim=array([], dtype=float64), mc_samples=64, "
                                                     "quantile=0.95)")
    assert repr(estimators.PolicyShiftSettings()) == "PolicyShiftSettings(quantile=0.95, mc_samples=128, resolution=0.0, action_cell=0.0)"


def test_an_ensemble_of_identical_members_is_one_gaussian():
    rng = np.random.default_rng(3)
    mean, log_std, target = gaussian_rows(rng, 400, 2, 0.3)
    single = estimators.model_error(mean, log_std, target)
    ensemble = estimators.ensemble_model_error([mean, mean, mean], np.stack([log_std] * 3), target)
    assert ensemble.nll.mean == pytest.approx(single.nll.mean, rel=1e-12)
    assert ensemble.tv_upper.mean == pytest.approx(single.tv_upper.mean, rel=1e-12)
    assert ensemble.tv_lower.mean == 0.0  # no closed form for a mixture
    both = math.hypot(ensemble.tv.std_error, single.tv.std_error)
    assert abs(ensemble.tv.mean - single.tv.mean) < SE * both


def test_error_by_depth_splits_the_rows_by_depth():
    rng = np.random.default_rng(4)
    depth = np.repeat([1, 2, 3], 200)
    mean, log_std, _ = gaussian_rows(rng, 600, 2, 0.0)
    target = mean + 0.05 * depth[:, None] * rng.normal(0, 1, mean.shape)  # error grows with depth
    by_depth = estimators.error_by_depth(mean, log_std, target, depth, 3)
    assert [x.tv.n for x in by_depth] == [200, 200, 200]
    profile = [x.tv.mean for x in by_depth]
    assert profile[0] < profile[1] < profile[2]
    for j in (1, 2, 3):
        rows = depth == j
        assert by_depth[j - 1].nll.mean == pytest.approx(
            estimators.model_error(mean[rows], log_std[rows], target[rows]).nll.mean, rel=1e-12)


def test_policy_shift_kl_is_the_closed_form_and_the_tv_is_bracketed():
    rng = np.random.default_rng(5)
    mean_d, log_std_d = rng.normal(0, 1, (500, 2)), rng.uniform(-1, 0, (500, 2))
    mean_pi, log_std_pi = mean_d + 0.3, log_std_d + 0.1
    shift = estimators.policy_shift(mean_pi, log_std_pi, mean_d, log_std_d)
    var_d, var_pi = np.exp(2 * log_std_d), np.exp(2 * log_std_pi)
    kl = np.sum(log_std_pi - log_std_d + (var_d + (mean_d - mean_pi) ** 2) / (2 * var_pi) - 0.5, axis=1)
    assert shift.kl.mean == pytest.approx(kl.mean(), rel=1e-12)
    assert shift.tv_lower.mean <= shift.tv.mean + SE * shift.tv.std_error
    assert shift.tv.mean - SE * shift.tv.std_error <= shift.tv_upper.mean
    assert shift.tv.quantile_level == 0.95 and shift.tv.quantile <= shift.tv.max


def test_policy_shift_at_a_resolution_is_the_tv_of_the_jittered_gaussians():
    # One dimension: TV(N(m1, v1 + s^2), N(m2, v2 + s^2)) with equal jittered variances is
    # 2 Phi(|m1 - m2| / (2 sigma)) - 1 = erf(|m1 - m2| / (2 sqrt(2) sigma)).
    s, rows = 0.5, 400
    mean_pi, mean_d = np.full((rows, 1), 0.6), np.zeros((rows, 1))
    log_std = np.full((rows, 1), np.log(0.2))
    settings = estimators.PolicyShiftSettings(mc_samples=1000, resolution=s)
    shift = estimators.policy_shift(mean_pi, log_std, mean_d, log_std, settings=settings, seed=3)
    sigma = np.sqrt(0.2 ** 2 + s ** 2)
    want = math.erf(0.6 / (2 * math.sqrt(2) * sigma))
    assert shift.tv.mean == pytest.approx(want, abs=SE * shift.tv.std_error + 1e-9)
    raw = estimators.policy_shift(mean_pi, log_std, mean_d, log_std, seed=3)
    assert shift.tv.mean < raw.tv.mean  # Data processing.


def test_policy_shift_in_action_cells_merges_saturated_policies():
    # Pre-tanh means 3 and 4 with sd 0.1: disjoint before tanh, both in the top cell [0.9, 1].
    rows = 50
    mean_pi, mean_d = np.full((rows, 2), 3.0), np.full((rows, 2), 4.0)
    log_std = np.full((rows, 2), np.log(0.1))
    cells = estimators.policy_shift(
        mean_pi, log_std, mean_d, log_std, settings=estimators.PolicyShiftSettings(action_cell=0.1), seed=1)
    raw = estimators.policy_shift(mean_pi, log_std, mean_d, log_std, seed=1)
    assert raw.tv_lower.mean > 0.999
    assert cells.tv.max < 1e-12 and cells.kl.max < 1e-12
    with pytest.raises(ValueError, match="resolution and action_cell"):
        estimators.PolicyShiftSettings(resolution=0.3, action_cell=0.1)


def test_no_shift_is_zero():
    mean, log_std = np.zeros((10, 3)), np.zeros((10, 3))
    shift = estimators.policy_shift(mean, log_std, mean, log_std)
    assert shift.kl.max == 0.0 and shift.tv_upper.max == 0.0
    assert shift.tv.max < 1e-15  # log-density differences of identical Gaussians round to ~1e-16


def test_fit_slope_is_least_squares():
    rng = np.random.default_rng(6)
    x = np.linspace(0.1, 0.6, 12)
    y = 0.05 + 0.4 * x + rng.normal(0, 0.01, x.size)
    fit = estimators.fit_slope(x, y)
    slope, intercept = np.polyfit(x, y, 1)
    assert (fit.slope, fit.intercept) == (pytest.approx(slope, rel=1e-10), pytest.approx(intercept, rel=1e-10))
    residual = y - (intercept + slope * x)
    sigma2 = residual @ residual / (x.size - 2)
    assert fit.slope_std_error == pytest.approx(math.sqrt(sigma2 / np.sum((x - x.mean()) ** 2)), rel=1e-9)
    se = rng.uniform(0.005, 0.02, x.size)
    weighted = estimators.fit_slope(x, y, se)
    w_slope, w_intercept = np.polyfit(x, y, 1, w=1 / se)  # polyfit weights multiply the residuals
    assert (weighted.slope, weighted.intercept) == (pytest.approx(w_slope, rel=1e-9),
                                                    pytest.approx(w_intercept, rel=1e-9))
    assert math.isnan(weighted.residual_std)


def test_results_have_readable_reprs():
    fit = estimators.fit_slope([0.1, 0.2, 0.3], [0.1, 0.2, 0.31])
    assert repr(fit).startswith("SlopeFit(n=3, slope=")
    assert repr(estimators.model_error([0.0], [0.0], [0.0]).tv).startswith("Summary(n=1, mean=")


ROWS = dict(mean=np.zeros((4, 2)), log_std=np.zeros((4, 2)), target=np.zeros((4, 2)))
BAD = [
    (estimators.model_error, dict(ROWS, target=np.zeros((4, 3))), "target must have the shape of mean (4x2), got 4x3"),
    (estimators.model_error, dict(ROWS, log_std=np.full((4, 2), np.nan)), "log_std must have finite entries"),
    (estimators.model_error, dict(ROWS, mean=np.zeros((4, 2, 1))), "mean must be a 2-D array"),
    (estimators.model_error, dict(ROWS, mean="zeros"), "mean must be a number or an array of numbers"),
    (estimators.ModelErrorSettings, dict(resolution=0.0), "resolution must be finite and > 0"),
    (estimators.ModelErrorSettings, dict(resolution_per_dim=[0.1, -1]), "resolution_per_dim[1] must be finite and > 0"),
    (estimators.ModelErrorSettings, dict(mc_samples=1), "mc_samples must be an integer >= 2"),
    (estimators.ModelErrorSettings, dict(quantile=1.0), "quantile must be in (0, 1)"),
    (estimators.PolicyShiftSettings, dict(mc_samples=0), "mc_samples must be an integer >= 2"),
    (estimators.PolicyShiftSettings, dict(resolution=11.0), "resolution must be in [0, 10]"),
    (estimators.model_error, dict(ROWS, settings=estimators.ModelErrorSettings(resolution_per_dim=[0.1])),
     "resolution_per_dim must be empty or have one"),
    (estimators.ensemble_model_error, dict(member_mean=np.zeros((2, 4, 2)), member_log_std=np.zeros((3, 4, 2)),
                                           target=ROWS["target"]), "member_log_std must hold one matrix per member"),
    (estimators.ensemble_model_error, dict(member_mean=np.zeros((4, 2)), member_log_std=np.zeros((1, 4, 2)),
                                           target=ROWS["target"]), "member_mean must be a 3-D array"),
    (estimators.error_by_depth, dict(ROWS, depth=[1, 2, 2, 4], k_max=3), "depth[3] must be in [1, k_max = 3], got 4"),
    (estimators.error_by_depth, dict(ROWS, depth=[1, 1.5, 2, 2], k_max=2), "depth[1] must be an integer"),
    (estimators.error_by_depth, dict(ROWS, depth=[1, 1, 1, 1], k_max=2), "depth 2 has no rows"),
    (estimators.policy_shift, dict(mean_pi=np.zeros((3, 1)), log_std_pi=np.zeros((3, 1)), mean_d=np.zeros((2, 1)),
                                   log_std_d=np.zeros((3, 1))), "mean_d must have the shape of mean_pi"),
    (estimators.fit_slope, dict(eps_pi=[0.1, 0.1, 0.1], eps_m_prime=[0.1, 0.2, 0.3]), "eps_pi must not be constant"),
    (estimators.fit_slope, dict(eps_pi=[0.1, 0.2], eps_m_prime=[0.1, 0.2]),
     "the slope fit needs at least 3 points (eps_pi, eps_m_prime)"),
    (estimators.fit_slope, dict(eps_pi=[0.1, 0.2, 0.3], eps_m_prime=[0.1, 0.2, 0.3], eps_m_prime_std_error=[1, 0, 1]),
     "eps_m_prime_std_error must be finite and > 0"),
]


@pytest.mark.parametrize("function,kwargs,message", BAD, ids=[m for _, _, m in BAD])
def test_bad_input_raises_value_error_naming_the_parameter(function, kwargs, message):
    with pytest.raises(ValueError) as error:
        function(**kwargs)
    assert str(error.value).startswith(message)
