"""A toy model-based training loop that picks its branch length k from the bounds.

Each epoch the loop collects real transitions with its current policy, fits a linear
Gaussian dynamics model by least squares to the (mildly nonlinear) real dynamics, nudges
its linear Gaussian policy, and then
measures, with m3po.estimators, what the bounds need:

    eps_pi  the policy's shift against the data-collection policy pi_D (Definition 2),
    eps_m   the model's error on held-out pi_D transitions (Definition 1),
    eps_m'  its error on fresh transitions of the current policy (Theorem 3),
    E_j     its error after j open-loop model steps along recorded actions (docs/theory.md,
            "Estimators and the depth-aware discrepancy"),

and asks m3po.bounds.choose_k for the next epoch's k: once from Theorem 3's tight form
(one eps_m' for every depth) and once from the depth-aware discrepancy (one E_j per
depth). A real trainer would roll its model out k steps from real states; this one only
prints the choice. Only numpy and m3po are needed.

    PYTHONPATH=build/python /usr/bin/python3 examples/choose_k_in_a_python_trainer.py --epochs 6
"""

import argparse

import numpy as np

import m3po

GAMMA = 0.99
K_MAX = 10
STATE_DIMS = 2
NOISE = 0.05  # Standard deviation of the real dynamics' noise.
# The TV's resolution s (docs/estimators.md): fixed for the whole run, so epochs compare.
MODEL_ERROR = m3po.estimators.ModelErrorSettings(resolution=0.1)
A_TRUE = np.array([[0.95, 0.10], [-0.10, 0.95]])
B_TRUE = np.array([[0.0], [0.2]])


def real_step(states, actions, rng):
    """The real dynamics: linear plus a sine the linear model cannot represent."""
    noise = NOISE * rng.standard_normal(states.shape)
    return states @ A_TRUE.T + actions @ B_TRUE.T + 0.1 * np.sin(2.0 * states) + noise


class LinearPolicy:
    """a = theta s + N(0, std^2): a Gaussian head, so its pre-tanh mean and log-std are plain."""

    def __init__(self, theta, std=0.3):
        self.theta, self.log_std = np.array(theta, dtype=float), np.log(std)

    def head(self, states):
        mean = states @ self.theta.T
        return mean, np.full_like(mean, self.log_std)

    def act(self, states, rng):
        mean, log_std = self.head(states)
        return mean + np.exp(log_std) * rng.standard_normal(mean.shape)


def rollout(policy, episodes, steps, rng):
    """Real trajectories: states (episodes x steps+1 x dims), actions (episodes x steps x 1)."""
    states = np.zeros((episodes, steps + 1, STATE_DIMS))
    states[:, 0] = rng.normal(0.0, 1.0, (episodes, STATE_DIMS))
    actions = np.zeros((episodes, steps, 1))
    for t in range(steps):
        actions[:, t] = policy.act(states[:, t], rng)
        states[:, t + 1] = real_step(states[:, t], actions[:, t], rng)
    return states, actions


class LinearModel:
    """p_theta(s'|s, a) = N(W [s, a], diag(sigma^2)), fitted by least squares on (s, a) -> s'."""

    def fit(self, states, actions):
        x = np.concatenate([states[:, :-1], actions], axis=2).reshape(-1, STATE_DIMS + 1)
        y = states[:, 1:].reshape(-1, STATE_DIMS)
        self.w, *_ = np.linalg.lstsq(x, y, rcond=None)
        self.log_std = np.log(np.std(y - x @ self.w, axis=0))

    def predict(self, states, actions):
        mean = np.concatenate([states, actions], axis=-1) @ self.w
        return mean, np.broadcast_to(self.log_std, mean.shape)


def one_step_rows(model, states, actions):
    """The model's Gaussian and the real next state for every recorded step, one per row."""
    mean, log_std = model.predict(states[:, :-1], actions)
    return mean.reshape(-1, STATE_DIMS), log_std.reshape(-1, STATE_DIMS), states[:, 1:].reshape(-1, STATE_DIMS)


def depth_rows(model, states, actions, rng):
    """j-step open-loop predictions along the recorded actions from each real start, j = 1..K_MAX.

    The intermediate model states are sampled, so each row's Gaussian is the last step's given
    its sampled path (docs/estimators.md, "Per-depth model error")."""
    means, log_stds, targets, depths = [], [], [], []
    starts = states.shape[1] - 1 - K_MAX
    for t in range(0, starts, 5):
        s = states[:, t]
        for j in range(1, K_MAX + 1):
            mean, log_std = model.predict(s, actions[:, t + j - 1])
            means.append(mean), log_stds.append(log_std), targets.append(states[:, t + j])
            depths.append(np.full(len(s), j))
            s = mean + np.exp(log_std) * rng.standard_normal(mean.shape)
    return np.concatenate(means), np.concatenate(log_stds), np.concatenate(targets), np.concatenate(depths)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--epochs", type=int, default=6)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)

    pi_data = LinearPolicy([[0.0, 0.0]])  # The data-collection policy pi_D of this run.
    policy = LinearPolicy([[0.0, 0.0]])
    model = LinearModel()
    data_s, data_a = rollout(pi_data, 4, 60, rng)
    held_s, held_a = rollout(pi_data, 4, 60, rng)  # Held-out pi_D data: never fitted on.
    slope_x, slope_y, slope_se = [], [], []
    k = 1
    print(f"gamma = {GAMMA}, k_max = {K_MAX}, TV resolution s = {MODEL_ERROR.resolution}, seed = {args.seed}")
    print("epoch  samples  k used  eps_pi  eps_m  eps_m'  E_1 .. E_kmax  next k: theorem 3  depth  C(depth)")
    for epoch in range(args.epochs):
        model.fit(data_s, data_a)
        # The stand-in for policy improvement: theta drifts away from pi_D's.
        policy.theta += np.array([[0.05, 0.08]])
        fresh_s, fresh_a = rollout(policy, 4, 60, rng)  # The current policy's data, not yet fitted on.
        seed = int(rng.integers(2**32))  # One seed per estimate keeps the run repeatable.

        mean_pi, log_std_pi = policy.head(fresh_s[:, :-1].reshape(-1, STATE_DIMS))
        mean_d, log_std_d = pi_data.head(fresh_s[:, :-1].reshape(-1, STATE_DIMS))
        eps_pi = m3po.estimators.policy_shift(mean_pi, log_std_pi, mean_d, log_std_d, seed=seed).tv.quantile
        eps_m = m3po.estimators.model_error(*one_step_rows(model, held_s, held_a), settings=MODEL_ERROR,
                                            seed=seed).tv.mean
        fresh = m3po.estimators.model_error(*one_step_rows(model, fresh_s, fresh_a), settings=MODEL_ERROR,
                                            seed=seed)
        by_depth = m3po.estimators.error_by_depth(*depth_rows(model, fresh_s, fresh_a, rng), K_MAX,
                                                  settings=MODEL_ERROR, seed=seed)
        e_j = np.array([estimate.tv.mean for estimate in by_depth])

        theorem3 = m3po.bounds.choose_k(3, "tight", GAMMA, K_MAX, eps_pi=eps_pi, eps_m_prime=fresh.tv.mean)
        depth = m3po.bounds.choose_k("depth", "tight", GAMMA, K_MAX, eps_pi=eps_pi, eps_m_prime_by_depth=e_j)
        print(f"{epoch:5d}  {data_a.size:7d}  {k:6d}  {eps_pi:6.3f}  {eps_m:5.3f}  {fresh.tv.mean:6.3f}  "
              f"{e_j[0]:.2f} .. {e_j[-1]:.2f}  {theorem3.k:17d}  {depth.k:5d}  {depth.discrepancy:8.1f}")
        k = depth.k  # The next epoch's branch length.

        # Assumption 5's slope d eps_m' / d eps_pi across policy ages (Figure 10).
        slope_x.append(eps_pi), slope_y.append(fresh.tv.mean), slope_se.append(fresh.tv.std_error)
        data_s = np.concatenate([data_s, fresh_s])
        data_a = np.concatenate([data_a, fresh_a])
    if len(slope_x) >= 3:
        fit = m3po.estimators.fit_slope(slope_x, slope_y, slope_se)
        print(f"d eps_m'/d eps_pi = {fit.slope:.3f} +- {fit.slope_std_error:.3f} "
              f"(intercept {fit.intercept:.3f}, eps_m at the last epoch {eps_m:.3f})")


if __name__ == "__main__":
    main()
