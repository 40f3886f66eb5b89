"""copy.deepcopy of environments and policies: a copy continues exactly, and apart from the original."""

import copy
import pathlib

import gymnasium
import numpy as np
import pytest

import fishpolo

SHIPPED = pathlib.Path(__file__).resolve().parents[2] / "strategies" / "policies" / "default-blocker.bin"


def play_blocker(env, actions):
    """Observations, rewards and ends of `actions` from the env's current state, as bytes to compare."""
    out = []
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        out.append((obs.tobytes(), reward, terminated, truncated))
        if terminated or truncated:
            break
    return out


@pytest.mark.parametrize("make", [
    lambda: fishpolo.BlockerEnv(max_steps=400),
    lambda: gymnasium.make("fishpolo/Blocker-v0", max_steps=400),
    lambda: fishpolo.BlockerEnv(max_steps=400, action_type="continuous", action_repeat=3),
])
def test_a_copied_blocker_env_continues_exactly_and_apart(make):
    env = make()
    env.reset(seed=2_000_017)
    rng = np.random.default_rng(4)
    # Seeded actions only: an unseeded `action_space.sample()` could end the trial within these steps.
    for a, x in zip(rng.integers(0, 5, size=60), rng.uniform(-1, 1, size=60)):
        env.step(np.array([x], dtype=np.float32) if env.unwrapped.action_type == "continuous" else int(a))
    first, second = copy.deepcopy(env), copy.deepcopy(env)
    if env.unwrapped.action_type == "continuous":
        actions = [np.array([x], dtype=np.float32) for x in rng.uniform(-1, 1, size=200)]
    else:
        actions = [int(a) for a in rng.integers(0, 5, size=400)]
    # The first copy plays other actions first: neither the original nor the second copy may notice.
    play_blocker(first, actions[::-1][:30])
    original = play_blocker(env, actions)
    assert len(original) > 30
    assert play_blocker(second, actions) == original
    # The environment's own random stream (unseeded resets) is copied too.
    again = copy.deepcopy(env)
    assert env.reset()[0].tobytes() == again.reset()[0].tobytes()


def test_a_copied_vector_env_continues_exactly_through_autoresets():
    vec = fishpolo.VectorBlockerEnv(4, max_steps=40, threads=1)
    vec.reset(seed=9)
    rng = np.random.default_rng(2)
    for _ in range(25):
        vec.step(rng.integers(0, 5, size=4))
    twin = copy.deepcopy(vec)
    ended = 0
    for _ in range(60):
        actions = rng.integers(0, 5, size=4)
        a, b = vec.step(actions), twin.step(actions)
        for x, y in zip(a[:4], b[:4]):
            assert np.asarray(x).tobytes() == np.asarray(y).tobytes()
        info_a, info_b = a[4], b[4]
        assert info_a.keys() == info_b.keys()
        if "final_obs" in info_a:
            assert info_a["_final_obs"].tolist() == info_b["_final_obs"].tolist()
            for x, y, done in zip(info_a["final_obs"], info_b["final_obs"], info_a["_final_obs"]):
                if done:
                    ended += 1
                    assert x.tobytes() == y.tobytes()
    assert ended >= 4  # every world's trial of 40 steps ended at least once
    twin.close()
    vec.close()


@pytest.mark.parametrize("blocker", ["handcoded", "random", "learned"])
def test_a_copied_parallel_env_keeps_its_hand_coded_blocker(blocker):
    policy = fishpolo.load_policy(SHIPPED) if blocker == "learned" else None
    env = fishpolo.parallel_env(agents=["attacker", "defender"], blocker=blocker, policy=policy, max_steps=500)
    env.reset(seed=2_000_003)
    commands = {"attacker": np.array([15, 7]), "defender": np.array([12, 8])}
    for _ in range(80):
        env.step(commands)
    twin = copy.deepcopy(env)

    def play(e):
        seen = []
        while e.agents:
            obs, rewards, *_ = e.step(commands)
            seen.append((obs["attacker"].tobytes(), rewards["attacker"], rewards["defender"]))
        return seen

    original = play(env)
    assert len(original) > 10
    assert play(twin) == original


def test_a_copied_learned_blocker_keeps_its_held_decision():
    policy = fishpolo.load_policy(SHIPPED)
    env = fishpolo.BlockerEnv(action_type="command", max_steps=600)
    env.reset(seed=2_000_011)
    for _ in range(73):  # mid-way through a held decision
        env.step(policy.act(env))
    env_twin, policy_twin = copy.deepcopy(env), copy.deepcopy(policy)

    def play(e, p):
        seen = []
        while True:
            obs, reward, terminated, truncated, _ = e.step(p.act(e))
            seen.append((obs.tobytes(), reward))
            if terminated or truncated:
                return seen

    original = play(env, policy)
    assert play(env_twin, policy_twin) == original
