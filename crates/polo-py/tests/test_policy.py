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


def test_evaluate_lists_each_seed_and_its_outcome():
    row = fishpolo.evaluate("handcoded", trials=6, first_seed=2_000_000, max_steps=800)
    assert row["seeds"].tolist() == list(range(2_000_000, 2_000_006))
    assert row["goals"].dtype == bool and int(row["goals"].sum()) == row["wins"]
    for seed, goal in zip(row["seeds"], row["goals"]):
        assert fishpolo.run_trial(int(seed), max_steps=800)["goal"] == goal


def test_a_python_agent_evaluates_on_the_rust_seeds():
    policy = fishpolo.load_policy(SHIPPED_POLICY)
    rust = fishpolo.evaluate("learned", trials=8, first_seed=2_000_000, policy=policy, max_steps=900)
    python = fishpolo.evaluate_agent(policy, trials=8, first_seed=2_000_000, name="shipped", max_steps=900)
    assert python["blocker"] == "shipped"
    assert python["seeds"].tolist() == rust["seeds"].tolist()
    assert python["goals"].tolist() == rust["goals"].tolist()
    assert python["wins"] == rust["wins"] and python["ci95"] == rust["ci95"]
    assert python["mean_steps_to_goal"] == rust["mean_steps_to_goal"]
    assert python["mean_total_reward"] == pytest.approx(rust["mean_total_reward"], rel=1e-12, abs=1e-12)
    # Any callable of the observation is an agent; here FORWARD every step.
    forward = fishpolo.evaluate_agent(lambda obs: 2, trials=3, first_seed=2_000_000, max_steps=200)
    assert forward["trials"] == 3 and forward["goals"].shape == (3,)


def test_compare_pairs_two_evaluations_seed_by_seed():
    policy = fishpolo.load_policy(SHIPPED_POLICY)
    learned = fishpolo.evaluate("learned", trials=30, first_seed=2_000_000, policy=policy, max_steps=1500)
    none = fishpolo.evaluate("none", trials=30, first_seed=2_000_000, max_steps=1500)
    c = fishpolo.compare(learned, none)
    a, b = learned["goals"], none["goals"]
    assert (c["first"], c["second"], c["trials"]) == ("learned", "none", 30)
    assert c["both"] == int(np.sum(a & b))
    assert c["first_only"] == int(np.sum(a & ~b)) and c["second_only"] == int(np.sum(~a & b))
    assert c["difference"] == pytest.approx(learned["win_rate"] - none["win_rate"], abs=1e-12)
    low, high = c["ci95"]
    assert low <= c["difference"] <= high and 0.0 < c["mcnemar_p"] <= 1.0
    same = fishpolo.compare(learned, learned)
    assert (same["difference"], same["mcnemar_p"], same["first_only"], same["second_only"]) == (0.0, 1.0, 0, 0)
    assert same["detectable_difference"] is None
    shifted = fishpolo.evaluate("none", trials=30, first_seed=2_000_001, max_steps=1500)
    with pytest.raises(ValueError):
        fishpolo.compare(learned, shifted)
    with pytest.raises(ValueError):
        fishpolo.compare(learned, {"goals": [True]})


def test_bad_agent_evaluations_raise():
    for trials in (0, -1, 2.5, True):
        with pytest.raises(ValueError):
            fishpolo.evaluate_agent(lambda obs: 2, trials=trials)
    with pytest.raises(ValueError):
        fishpolo.evaluate_agent(lambda obs: 2, trials=2, first_seed=-1)
    with pytest.raises(ValueError):
        fishpolo.evaluate_agent("not an agent", trials=2)
    with pytest.raises(ValueError):  # an action the environment refuses
        fishpolo.evaluate_agent(lambda obs: 7, trials=1, max_steps=10)
    with pytest.raises(ValueError):
        fishpolo._core.wilson_interval(5, 4)
