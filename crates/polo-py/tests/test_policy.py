"""The learned fuzzy blocker from Python, and the Rust evaluation."""

import pathlib

import numpy as np
import pytest

import fishpolo

SHIPPED_POLICY = pathlib.Path(__file__).resolve().parents[2] / "strategies" / "policies" / "default-blocker.bin"


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("run") / "policy.bin"
    rules = fishpolo.train_policy(path, trials=6, seed=3, max_steps=300)
    assert rules > 0
    return path


def assert_python_trials_are_rust_trials(policy, seeds, max_steps):
    """Steps `policy` in a BlockerEnv from Python on each seed; the rewards must be the Rust trial's, bit for bit."""
    env = fishpolo.BlockerEnv(action_type="command", max_steps=max_steps)
    for seed in seeds:
        rust = fishpolo.run_trial(seed, blocker="learned", policy=policy, max_steps=max_steps)
        env.reset(seed=seed)
        rewards = []
        while True:
            _, r, terminated, truncated, _ = env.step(policy.act(env))
            rewards.append(r)
            if terminated or truncated:
                break
        assert np.array(rewards).tobytes() == rust["rewards"].tobytes()


def test_learned_policy_in_blocker_env_is_the_rust_learned_trial(policy_file):
    policy = fishpolo.load_policy(policy_file)
    assert policy.rules > 0 and policy.hold_steps >= 1
    assert policy.push_beyond is None or policy.push_beyond > 0
    assert_python_trials_are_rust_trials(policy, (1_000_000, 1_000_001), max_steps=300)


def test_a_pushing_policy_is_the_rust_learned_trial_too():
    # The shipped policy pushes the disk while the defender is far from it and blocks beside the
    # interceptor's point (its policy selection adopted both); stepped from Python it must still be the
    # Rust game's learned trial, pushes and shifted point included.
    policy = fishpolo.load_policy(SHIPPED_POLICY)
    assert policy.push_beyond is not None and policy.push_beyond > 0
    assert policy.block_lateral != 0.0
    assert_python_trials_are_rust_trials(policy, (2_000_000, 2_000_001), max_steps=600)


def test_learned_policy_needs_command_actions(policy_file):
    policy = fishpolo.load_policy(policy_file)
    env = fishpolo.BlockerEnv(max_steps=50)
    env.reset(seed=0)
    with pytest.raises(ValueError):
        policy.act(env)


def test_learned_policy_as_the_parallel_envs_hand_coded_blocker(policy_file):
    policy = fishpolo.load_policy(policy_file)
    env = fishpolo.parallel_env(agents=["attacker"], policy=policy, max_steps=60)
    env.reset(seed=5)
    while env.agents:
        env.step({"attacker": np.array([15, 7])})


def test_missing_and_corrupt_policy_files(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.bin"):
        fishpolo.load_policy(tmp_path / "missing.bin")
    with pytest.raises(OSError):
        fishpolo.load_policy(tmp_path)  # a directory
    bad = tmp_path / "bad.bin"
    bad.write_bytes(b"not a policy file at all, just bytes")
    with pytest.raises(ValueError, match="bad.bin"):
        fishpolo.load_policy(bad)
    good = tmp_path / "good.bin"
    fishpolo.train_policy(good, trials=2, max_steps=50)
    truncated = tmp_path / "truncated.bin"
    truncated.write_bytes(good.read_bytes()[:-10])
    with pytest.raises(ValueError):
        fishpolo.load_policy(truncated)


def test_evaluate_gives_the_rust_win_rate():
    row = fishpolo.evaluate("handcoded", trials=4, max_steps=300)
    assert row["trials"] == 4 and 0.0 <= row["win_rate"] <= 1.0
    low, high = row["ci95"]
    assert low <= row["win_rate"] <= high
    with pytest.raises(ValueError):
        fishpolo.evaluate("learned", trials=2)
    with pytest.raises(ValueError):
        fishpolo.evaluate("goalkeeper", trials=2)
