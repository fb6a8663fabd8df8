"""endure.env: the PettingZoo parallel, Gymnasium and vector shapes over endure's worlds."""

import numpy as np
import pytest

import endure
import endure.env


def hold_then_pick(env_actions, rng, idle):
    """Random agents that choose a new task only when idle, else carry on (action 0)."""
    return np.where(idle, rng.integers(1, env_actions, size=idle.shape), 0)


def test_parallel_env_has_the_pettingzoo_shape():
    env = endure.env.ParallelEnv(iterations_per_step=5, max_steps=50, seed=2)
    assert env.possible_agents == [f"robot_{i}" for i in range(5)]
    space = env.action_space("robot_0")
    assert space.n == 1 + 5 + 2
    obs, infos = env.reset(seed=3)
    assert set(obs) == set(env.possible_agents) == set(infos)
    assert obs["robot_0"].shape == env.observation_space("robot_0").shape == (16,)
    assert obs["robot_0"].dtype == np.float32
    steps = 0
    while env.agents:
        actions = {a: space.sample() for a in env.agents}
        obs, rewards, terminations, truncations, infos = env.step(actions)
        assert set(obs) == set(rewards) == set(terminations) == set(truncations)
        steps += 1
    assert steps == 50 and all(truncations.values())
    with pytest.raises(RuntimeError):
        env.step({})


def test_deaths_remove_agents_and_cost_the_penalty():
    env = endure.env.ParallelEnv(overrides={"robots.initial_energy_pct": 0.5}, death_penalty=3.0)
    env.reset()
    total = 0.0
    while env.agents:
        _, rewards, terminations, _, _ = env.step({})
        total += sum(rewards.values())
    assert total == pytest.approx(-3.0 * 5)


def test_gymnasium_env_sums_the_team_reward_and_replays_by_seed():
    def episode(seed):
        env = endure.env.Env(iterations_per_step=10, max_steps=300)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        total, frames = 0.0, [obs.copy()]
        for _ in range(300):
            idle = obs[:, 6] + obs[:, 7] == 0  # neither fetching nor charging
            obs, reward, terminated, truncated, _ = env.step(hold_then_pick(8, rng, idle))
            total += reward
            frames.append(obs.copy())
            if terminated or truncated:
                break
        assert truncated
        return total, np.array(frames)

    a, frames_a = episode(4)
    b, frames_b = episode(4)
    assert a == b and np.array_equal(frames_a, frames_b)
    assert a > 0, "agents that fetch deliver something in 100 s"


def test_vector_env_is_shaped_by_worlds_and_robots_and_thread_independent():
    def run(threads):
        env = endure.env.VectorEnv(6, max_steps=30, threads=threads, seed=9)
        obs, _ = env.reset()
        assert obs.shape == (6, 5, 16)
        rng = np.random.default_rng(1)
        out = []
        for _ in range(70):
            obs, reward, term, trunc, infos = env.step(env.random_actions(rng))
            assert reward.shape == term.shape == trunc.shape == (6, 5)
            assert infos["done"].shape == (6,)
            out.append((obs, reward, term, infos["done"]))
        return out

    one, two = run(1), run(2)
    for a, b in zip(one, two):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)
    assert sum(int(d.sum()) for _, _, _, d in one) == 6 * 2  # episodes of 30 steps end twice


def test_bad_actions_are_errors():
    env = endure.env.VectorEnv(2)
    env.reset()
    with pytest.raises(ValueError, match="shaped"):
        env.step(np.zeros((3, 5), dtype=np.int32))
    with pytest.raises(IndexError, match="not in"):
        env.step(np.full((2, 5), 8, dtype=np.int32))
    with pytest.raises(TypeError):
        env.step(np.zeros((2, 5)))
    with pytest.raises(endure.InputError):
        endure.env.VectorEnv(0)
