"""The learned fuzzy blocker from Python, and the Rust evaluation."""

import pathlib
import struct

import numpy as np
import pytest
from gymnasium.error import ClosedEnvironmentError, ResetNeeded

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


def fnv1a64(data):
    """The checksum of the checked-file header (rl::checked)."""
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def forged_policy(path, old, new):
    """The shipped policy with the payload bytes `old` (once) replaced by `new`, re-checksummed."""
    data = SHIPPED_POLICY.read_bytes()
    header, payload = data[:28], data[28:]
    assert payload.count(old) == 1
    payload = payload.replace(old, new)
    path.write_bytes(header[:20] + struct.pack("<Q", fnv1a64(payload)) + payload)
    return path


def test_a_policy_learned_for_another_gate_is_refused(tmp_path):
    # The default tank's gate mouth is at (1.5, 0) m; a policy whose gate is mirrored would steer the
    # blocker against the wrong goal, and used to load without a word.
    gate = struct.pack("<dd", 1.5, 0.0)
    same = forged_policy(tmp_path / "same.bin", gate, gate)
    assert fishpolo.load_policy(same).rules == fishpolo.load_policy(SHIPPED_POLICY).rules
    mirrored = forged_policy(tmp_path / "mirrored.bin", gate, struct.pack("<dd", -1.5, 0.0))
    with pytest.raises(ValueError, match="gate"):
        fishpolo.load_policy(mirrored)


def test_policy_paths_must_be_paths(tmp_path, monkeypatch):
    with pytest.raises(TypeError):
        fishpolo.load_policy(None)  # used to look for a file named "None"
    with pytest.raises(TypeError):
        fishpolo.load_policy(123)
    assert fishpolo.load_policy(bytes(SHIPPED_POLICY)).rules > 0  # used to read the path "b'...'"
    monkeypatch.chdir(tmp_path)
    with pytest.raises(TypeError):
        fishpolo.train_policy(None, trials=1, max_steps=10)  # used to train and write ./None
    assert not (tmp_path / "None").exists()
    # Where the policy cannot be written is found before training (it used to be a plain OSError after).
    with pytest.raises(IsADirectoryError):
        fishpolo.train_policy(tmp_path, trials=2, max_steps=50)
    with pytest.raises(FileNotFoundError):
        fishpolo.train_policy(tmp_path / "no" / "such" / "policy.bin", trials=2, max_steps=50)
    for kwargs in ({"trials": 1.5}, {"trials": True}, {"trials": 1, "seed": -1}, {"trials": 1, "seed": 1.5},
                   {"trials": 1, "max_steps": 0}, {"trials": 1, "max_steps": 2**32}):
        with pytest.raises(ValueError):
            fishpolo.train_policy(tmp_path / "p.bin", **kwargs)


def test_a_policy_is_played_by_the_learned_blocker_only():
    policy = fishpolo.load_policy(SHIPPED_POLICY)
    learned = fishpolo.run_trial(2_000_000, blocker="learned", policy=policy, max_steps=300)
    # A policy alone means the learned blocker (it used to play the hand-coded one, ignoring it).
    assert fishpolo.run_trial(2_000_000, policy=policy, max_steps=300)["rewards"].tobytes() == \
        learned["rewards"].tobytes()
    for blocker in ("handcoded", "none", "random"):
        with pytest.raises(ValueError, match="no policy"):
            fishpolo.run_trial(1, blocker=blocker, policy=policy, max_steps=10)
        with pytest.raises(ValueError, match="no policy"):
            fishpolo.evaluate(blocker, 2, policy=policy, max_steps=10)
    with pytest.raises(ValueError):
        fishpolo.run_trial(1, policy=policy, actions=[2, 2], max_steps=10)
    with pytest.raises(ValueError):
        fishpolo.run_trial(1, blocker="none", changes=[0.0], max_steps=10)
    for call in (fishpolo.run_trial, lambda s, **kw: fishpolo.evaluate("learned", 2, first_seed=s, **kw)):
        with pytest.raises(TypeError, match="LearnedBlocker"):
            call(1, policy="policy.bin", max_steps=10)


def test_run_trial_and_evaluate_check_their_numbers():
    for seed in (-1, 2**64, 1.5, "3", True):
        with pytest.raises(ValueError, match="seed"):
            fishpolo.run_trial(seed, max_steps=10)
    for actions in ([1.9], [True], ["2"], [2**70]):
        with pytest.raises(ValueError):
            fishpolo.run_trial(1, actions=actions, max_steps=10)
    for changes in (["0.1"], [True], [0.1j]):
        with pytest.raises(ValueError):
            fishpolo.run_trial(1, changes=changes, max_steps=10)
    for kwargs in ({"trials": 2.5}, {"trials": True}, {"trials": fishpolo._core.MAX_TRIALS + 1},
                   {"trials": 2, "first_seed": 2.5}, {"trials": 2, "first_seed": -1},
                   {"trials": 2, "threads": True}, {"trials": 2, "threads": -1}, {"trials": 2, "max_steps": -1}):
        with pytest.raises(ValueError):
            fishpolo.evaluate("handcoded", **kwargs)
    with pytest.raises(ValueError, match="trials"):  # used to try to allocate the seeds (MemoryError)
        fishpolo.evaluate_agent(lambda obs: 2, trials=10**12)


def test_compare_checks_one_bool_goal_per_seed():
    for first in ({"seeds": [1, 2, 3], "goals": [True]},  # used to compare one seed out of three
                  {"seeds": [1, 2], "goals": [2, 0]},
                  {"seeds": [1, 2], "goals": [float("nan"), 0.0]},
                  {"seeds": [[1, 2]], "goals": [[True, False]]},
                  {"seeds": [1.5, 2.5], "goals": [True, False]}):
        second = {"seeds": first["seeds"], "goals": [False] * len(first["goals"])}
        with pytest.raises(ValueError):
            fishpolo.compare(first, second)
    ok = fishpolo.compare({"seeds": [1, 2], "goals": [True, False]}, {"seeds": [1, 2], "goals": [False, False]})
    assert ok["first_only"] == 1


def test_the_learned_blocker_acts_in_a_trial_in_play():
    policy = fishpolo.load_policy(SHIPPED_POLICY)
    env = fishpolo.BlockerEnv(action_type="command", max_steps=1)
    with pytest.raises(ResetNeeded):
        policy.act(env)
    env.reset(seed=1)
    env.step(policy.act(env))
    with pytest.raises(ResetNeeded):  # the trial ended
        policy.act(env)
    env.close()
    with pytest.raises(ClosedEnvironmentError):
        policy.act(env)
