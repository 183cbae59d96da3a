"""m3po.envs steps the CLI's environments: the same names, specs and episodes as `m3po env`."""

import numpy as np
import pytest

from m3po import envs


def zero_episode(env, seed):
    """Steps, return and switch steps (1-based, as `m3po env rollout` counts) of a zero-action episode."""
    obs, info = env.reset(seed)
    assert obs.shape == (env.spec.obs_dim,) and obs.dtype == np.float64
    total, switches = 0.0, []
    zero = np.zeros(env.spec.act_dim)
    while True:
        obs, reward, terminated, truncated, info = env.step(zero)
        total += reward
        if info["switched"]:
            switches.append({"step": env.step_count, "task": info["task"]})
        if terminated or truncated:
            end = "physics-error" if info["physics_error"] else "terminated" if terminated else "truncated"
            return {"steps": env.step_count, "return": total, "end": end, "switches": switches}


def test_the_names_are_the_clis(cli):
    names = envs.names()
    assert "hopper" in names and "halfcheetah-fwd-bwd" in names
    for name in names:
        info = cli("env", "info", name)
        spec = envs.make(name).spec
        assert (spec.name, spec.obs_dim, spec.act_dim) == (info["name"], info["obs_dim"], info["act_dim"])
        assert (spec.episode_steps, spec.frame_skip) == (info["episode_steps"], info["frame_skip"])
        assert (spec.timestep, spec.dt) == (info["timestep"], info["dt"])
        assert (spec.follows, spec.deviations, spec.task_process) == (info["reference"], info["deviations"],
                                                                       info["task_process"])
        assert spec.action_low.shape == spec.action_high.shape == (spec.act_dim,)


@pytest.mark.parametrize("name,seed", [("hopper", 3), ("halfcheetah-fwd-bwd", 5), ("point-mass", 1),
                                       ("ant-crippled-leg", 2)])
def test_a_zero_action_episode_equals_the_clis_bit_for_bit(cli, name, seed):
    # JSON prints 17 significant digits, so equal floats print equal.
    expected = cli("env", "rollout", name, "--policy", "zero", "--episodes", 2, "--seed", seed)["results"]
    env = envs.make(name)
    for episode in range(2):
        got = zero_episode(env, seed + episode)
        want = expected[episode]
        assert (got["steps"], got["end"], got["switches"]) == (want["steps"], want["end"], want["switches"])
        assert got["return"] == want["return"]


def test_the_hoppers_termination_and_reward_are_gyms():
    # Hopper-v4: reward = dx / dt + 1 - 1e-3 |a|^2; terminated once z <= 0.7 or |angle| >= 0.2 (docs/envs.md).
    env = envs.make("hopper")
    obs, _ = env.reset(0)
    assert not env.is_terminal(obs)
    action = np.array([0.5, -0.25, 1.0])
    rewards, healthy = [], []
    while True:
        obs, reward, terminated, truncated, info = env.step(action)
        rewards.append(reward - info["task_reward"])
        healthy.append(obs[0] > 0.7 and abs(obs[1]) < 0.2)
        if terminated or truncated:
            break
    assert terminated and not truncated and not healthy[-1] and all(healthy[:-1])
    # The part of the reward that is not the forward velocity: the healthy bonus, the bonus paid on the
    # terminating step too, less the control cost.
    np.testing.assert_allclose(rewards, 1.0 - 1e-3 * np.sum(action**2), rtol=0, atol=1e-12)
    with pytest.raises(RuntimeError, match="after the episode ended"):
        env.step(action)


def test_save_and_restore_continue_bit_for_bit():
    env = envs.make("halfcheetah-fwd-bwd")
    env.reset(7)
    rng = np.random.default_rng(0)
    for _ in range(150):
        env.step(rng.uniform(-1, 1, env.spec.act_dim))
    state = env.save_state()
    actions = rng.uniform(-1, 1, (300, env.spec.act_dim))
    first = [env.step(a) for a in actions]
    env.reset(99)  # anything in between
    env.restore_state(state)
    second = [env.step(a) for a in actions]
    for (o1, r1, t1, u1, i1), (o2, r2, t2, u2, i2) in zip(first, second):
        assert np.array_equal(o1, o2) and (r1, t1, u1, i1) == (r2, t2, u2, i2)
    assert any(i["switched"] for *_, i in first), "the 300 steps should cross a task switch"


def test_actions_are_clipped_to_the_bounds():
    a, b = envs.make("halfcheetah"), envs.make("halfcheetah")
    a.reset(4)
    b.reset(4)
    big = np.array([3.0, -7.0, 0.5, 1.0, -1.5, 0.0])
    oa, ra, *_ = a.step(big)
    ob, rb, *_ = b.step(np.clip(big, -1, 1))
    assert np.array_equal(oa, ob) and ra == rb


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="unknown.*hopper"):
        envs.make("no-such-env")
    env = envs.make("hopper")
    with pytest.raises(RuntimeError, match="before Reset"):
        env.step(np.zeros(3))
    env.reset(0)
    with pytest.raises(ValueError, match="action has 2 entries, expected act_dim = 3"):
        env.step([0.0, 0.0])
    with pytest.raises(ValueError, match=r"action\[1\] is not finite"):
        env.step([0.0, np.nan, 0.0])
    with pytest.raises(ValueError, match="obs has 3 entries"):
        env.is_terminal(np.zeros(3))
    with pytest.raises(ValueError):
        env.restore_state(envs.make("point-mass").save_state())
    with pytest.raises(ValueError):
        env.restore_state(env.save_state()[:10])
