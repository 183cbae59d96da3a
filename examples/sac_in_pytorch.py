"""SAC in PyTorch on m3po's environments: a reference learner beside `m3po train --algo sac`.

An independent implementation of soft actor-critic (Haarnoja et al. 2018, "Soft Actor-Critic
Algorithms and Applications", Algorithm 1 and Table 1: 2 x 256 ReLU networks, Adam at 3e-4,
batch 256, gamma 0.99, target smoothing 0.005, one gradient step per environment step, a
learned temperature with target entropy -|A|), trained on an environment of m3po.envs, so that
its returns compare with the C++ learner's on exactly the same task, reset distribution and
reward. Its defaults are sweeps/configs/sac-training.ini's: 5,000 uniform random steps first,
then evaluation every 1,000 steps over 10 episodes of the deterministic action tanh(mean).

What it does not share with agent/policy/sac.cc: the code (written from the paper, in PyTorch,
float32), the log-std clip to [-20, 2] (softlearning's, not the C++ learner's smooth bound into
[-5, 2]), and the order of the three updates (critics, then the actor on the updated critics,
then the temperature, as softlearning; the C++ learner takes every gradient first).

It writes OUT/progress.csv, rewritten whole after every evaluation through a temporary file, with
the columns `m3po plot curves` reads (samples, epoch, return_mean, return_std, the estimates as
nan, k as nan, seed, algo = sac-torch, env) and q_loss, policy_loss, alpha, wall_time; and
OUT/config.ini with its settings. There is no checkpoint: an interrupted run starts over.

    LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-openmp PYTHONPATH=build/python \\
        /usr/bin/python3 examples/sac_in_pytorch.py --env hopper --seed 0 --out out/sac-torch/hopper-0
    build/bin/m3po plot curves --runs out/sac-torch/hopper-0 results/sac-gym/hopper__sac__none__seed0 \\
        --out hopper.png

Debian's python3-torch links the reference BLAS, which makes a 256-wide update some ten times
slower; libopenblas0-openmp and the LD_LIBRARY_PATH above fix that (docs/performance.md).
"""

import argparse
import math
import os
import pathlib
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F

from m3po import envs

COLUMNS = ["samples", "epoch", "return_mean", "return_std", "eps_m", "eps_pi", "eps_m_prime", "slope", "k", "seed",
           "algo", "env", "wall_time", "q_loss", "policy_loss", "alpha"]
LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", default="hopper", help="an m3po.envs name (default hopper)")
    p.add_argument("--seed", type=int, default=0, help="seeds torch, the replay sampling and the episodes")
    p.add_argument("--out", required=True, help="folder for progress.csv and config.ini")
    p.add_argument("--steps", type=int, default=100_000, help="environment steps (default 100,000)")
    p.add_argument("--random-steps", type=int, default=5_000, help="uniform random steps first (default 5,000)")
    p.add_argument("--eval-every", type=int, default=1_000, help="steps between evaluations (default 1,000)")
    p.add_argument("--eval-episodes", type=int, default=10, help="episodes per evaluation (default 10)")
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--hidden", type=int, default=256, help="units of each of the two hidden layers")
    p.add_argument("--lr", type=float, default=3e-4, help="Adam's step size for actor, critics and temperature")
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--tau", type=float, default=0.005)
    p.add_argument("--threads", type=int, default=1, help="torch.set_num_threads (default 1)")
    a = p.parse_args(argv)
    for name in ("steps", "eval_every", "eval_episodes", "batch_size", "hidden", "threads"):
        if getattr(a, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be >= 1, got {getattr(a, name)}")
    if not 0 <= a.random_steps <= a.steps:
        p.error(f"--random-steps must be in [0, --steps], got {a.random_steps}")
    if a.seed < 0:
        p.error(f"--seed must be >= 0, got {a.seed}")
    if a.env not in envs.names():
        p.error(f"--env: unknown environment '{a.env}' (known: {', '.join(envs.names())})")
    return a


def mlp(inputs, outputs, hidden):
    return torch.nn.Sequential(torch.nn.Linear(inputs, hidden), torch.nn.ReLU(), torch.nn.Linear(hidden, hidden),
                               torch.nn.ReLU(), torch.nn.Linear(hidden, outputs))


class Actor(torch.nn.Module):
    """A tanh-squashed Gaussian pi(a | o), rescaled to the action bounds."""

    def __init__(self, obs_dim, act_dim, hidden, low, high):
        super().__init__()
        self.net = mlp(obs_dim, 2 * act_dim, hidden)
        self.register_buffer("scale", torch.as_tensor((high - low) / 2, dtype=torch.float32))
        self.register_buffer("centre", torch.as_tensor((high + low) / 2, dtype=torch.float32))

    def head(self, obs):
        mean, log_std = self.net(obs).chunk(2, dim=-1)
        return mean, log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)

    def sample(self, obs):
        """A reparameterised action and log pi(a | o), the tanh's Jacobian included."""
        mean, log_std = self.head(obs)
        u = mean + log_std.exp() * torch.randn_like(mean)
        log_n = (-0.5 * ((u - mean) / log_std.exp()).square() - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        # log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), stable for large |u|.
        log_jacobian = (2 * (math.log(2) - u - F.softplus(-2 * u)) + self.scale.log()).sum(-1)
        return self.centre + self.scale * torch.tanh(u), log_n - log_jacobian

    def deterministic(self, obs):
        return self.centre + self.scale * torch.tanh(self.head(obs)[0])


class Replay:
    def __init__(self, capacity, obs_dim, act_dim):
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.action = np.zeros((capacity, act_dim), np.float32)
        self.reward = np.zeros(capacity, np.float32)
        self.done = np.zeros(capacity, np.float32)
        self.size = 0

    def add(self, obs, action, reward, next_obs, terminated):
        i = self.size
        self.obs[i], self.action[i], self.reward[i], self.next_obs[i], self.done[i] = (
            obs, action, reward, next_obs, float(terminated))
        self.size += 1

    def sample(self, rng, n):
        i = rng.integers(0, self.size, n)
        return tuple(torch.from_numpy(x[i]) for x in (self.obs, self.action, self.reward, self.next_obs, self.done))


class Sac:
    def __init__(self, spec, a):
        low, high = spec.action_low, spec.action_high
        self.actor = Actor(spec.obs_dim, spec.act_dim, a.hidden, low, high)
        self.q = torch.nn.ModuleList(mlp(spec.obs_dim + spec.act_dim, 1, a.hidden) for _ in range(2))
        self.q_target = torch.nn.ModuleList(mlp(spec.obs_dim + spec.act_dim, 1, a.hidden) for _ in range(2))
        self.q_target.load_state_dict(self.q.state_dict())
        self.q_target.requires_grad_(False)
        self.log_alpha = torch.zeros(1, requires_grad=True)  # alpha = 1 at the start, as softlearning
        self.target_entropy = -float(spec.act_dim)
        self.q_opt = torch.optim.Adam(self.q.parameters(), lr=a.lr)
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=a.lr)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=a.lr)
        self.gamma, self.tau = a.gamma, a.tau

    def q_min(self, nets, obs, action):
        x = torch.cat([obs, action], -1)
        return torch.min(nets[0](x), nets[1](x)).squeeze(-1)

    def update(self, obs, action, reward, next_obs, done):
        alpha = self.log_alpha.exp().detach()
        with torch.no_grad():
            next_action, next_logp = self.actor.sample(next_obs)
            # Only a termination stops the bootstrap; a time limit's last step keeps it.
            y = reward + self.gamma * (1 - done) * (self.q_min(self.q_target, next_obs, next_action) -
                                                    alpha * next_logp)
        x = torch.cat([obs, action], -1)
        q_loss = sum(F.mse_loss(q(x).squeeze(-1), y) for q in self.q)
        self.q_opt.zero_grad()
        q_loss.backward()
        self.q_opt.step()

        self.q.requires_grad_(False)
        new_action, logp = self.actor.sample(obs)
        policy_loss = (alpha * logp - self.q_min(self.q, obs, new_action)).mean()
        self.actor_opt.zero_grad()
        policy_loss.backward()
        self.actor_opt.step()
        self.q.requires_grad_(True)

        alpha_loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.alpha_opt.zero_grad()
        alpha_loss.backward()
        self.alpha_opt.step()

        with torch.no_grad():
            for target, source in zip(self.q_target.parameters(), self.q.parameters()):
                target.lerp_(source, self.tau)
        return q_loss.item(), policy_loss.item()

    @torch.no_grad()
    def act(self, obs, deterministic):
        o = torch.as_tensor(obs, dtype=torch.float32)[None]
        a = self.actor.deterministic(o) if deterministic else self.actor.sample(o)[0]
        return a[0].double().numpy()


def evaluate(sac, env, episodes, seeds):
    returns = []
    for _ in range(episodes):
        obs, _ = env.reset(int(seeds.integers(2**63)))
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(sac.act(obs, deterministic=True))
            total += reward
            done = terminated or truncated
        returns.append(total)
    return float(np.mean(returns)), float(np.std(returns, ddof=1)) if episodes > 1 else 0.0


def write_atomically(path, text):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def main(argv):
    a = parse_args(argv)
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    # Independent streams for the random steps, the replay batches and the two sets of episodes.
    action_rng, batch_rng, train_seeds, eval_seeds = (np.random.default_rng(s)
                                                      for s in np.random.SeedSequence(a.seed).spawn(4))
    env, eval_env = envs.make(a.env), envs.make(a.env)
    spec = env.spec
    sac = Sac(spec, a)
    replay = Replay(a.steps, spec.obs_dim, spec.act_dim)

    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    settings = {k: v for k, v in vars(a).items() if k != "out"}
    write_atomically(out / "config.ini", "".join(f"{k.replace('_', '-')} = {v}\n" for k, v in settings.items()) +
                     f"# torch {torch.__version__}, log-std clip [{LOG_STD_MIN:g}, {LOG_STD_MAX:g}]\n")
    rows, losses, start = [], [], time.perf_counter()
    obs, _ = env.reset(int(train_seeds.integers(2**63)))
    for t in range(1, a.steps + 1):
        if t <= a.random_steps:
            action = action_rng.uniform(spec.action_low, spec.action_high)
        else:
            action = sac.act(obs, deterministic=False)
        next_obs, reward, terminated, truncated, _ = env.step(action)
        replay.add(obs, action, reward, next_obs, terminated)
        obs = env.reset(int(train_seeds.integers(2**63)))[0] if terminated or truncated else next_obs
        if t > a.random_steps:
            losses.append(sac.update(*replay.sample(batch_rng, a.batch_size)))
        if t % a.eval_every == 0:
            mean, std = evaluate(sac, eval_env, a.eval_episodes, eval_seeds)
            q_loss, policy_loss = np.mean(losses, axis=0) if losses else (math.nan, math.nan)
            alpha = sac.log_alpha.exp().item() if losses else math.nan
            losses.clear()
            rows.append([t, t // a.eval_every - 1, mean, std] + [math.nan] * 5 +
                        [a.seed, "sac-torch", a.env, time.perf_counter() - start, q_loss, policy_loss, alpha])
            write_atomically(out / "progress.csv", ",".join(COLUMNS) + "\n" +
                             "".join(",".join(f"{v:.9g}" if isinstance(v, float) else str(v) for v in row) + "\n"
                                     for row in rows))
            print(f"{t} steps: return {mean:.1f} +- {std:.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
