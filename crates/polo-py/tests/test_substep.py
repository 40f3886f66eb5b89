"""The physics sub-step keyword: the calibrated 0.01 s by default, a coarser world on request, and
every entry point playing the same world for the same value."""

import math

import numpy as np
import pytest

import fishpolo
from rust_replay import play_beside_rust

SHORT = 200
COARSE = 0.02


def test_the_default_is_the_calibrated_sub_step():
    env = fishpolo.BlockerEnv(max_steps=SHORT)
    assert env.core.substep == 0.01
    default, _ = env.reset(seed=5)
    explicit, _ = fishpolo.BlockerEnv(max_steps=SHORT, substep=0.01).reset(seed=5)
    assert default.tobytes() == explicit.tobytes()
    assert fishpolo.BlockerEnv(substep=COARSE).core.substep == COARSE


def test_a_coarse_env_is_the_coarse_rust_game_and_differs_from_the_default():
    seed = 1_000_003
    actions = [(i // 7) % 5 for i in range(SHORT)]
    rust = fishpolo.run_trial(seed, actions=actions, max_steps=SHORT, substep=COARSE)
    default = fishpolo.run_trial(seed, actions=actions, max_steps=SHORT)
    env = fishpolo.BlockerEnv(max_steps=SHORT, substep=COARSE)
    rewards, _ = play_beside_rust(env, seed, actions, rust)
    assert rewards.tobytes() == rust["rewards"].tobytes()
    # The same start, then another trajectory.
    assert rust["observed"][0].tobytes() == default["observed"][0].tobytes()
    steps = min(rust["steps"], default["steps"])
    assert rust["observed"][:steps].tobytes() != default["observed"][:steps].tobytes()


def test_the_vector_env_plays_the_coarse_single_envs():
    n = 3
    vec = fishpolo.VectorBlockerEnv(n, max_steps=30, threads=2, substep=COARSE)
    obs, _ = vec.reset(seed=40)
    singles = [fishpolo.BlockerEnv(max_steps=30, substep=COARSE) for _ in range(n)]
    for i, e in enumerate(singles):
        assert e.reset(seed=40 + i)[0].tobytes() == obs[i].tobytes()
    rng = np.random.default_rng(3)
    for _ in range(20):
        actions = rng.integers(0, 5, size=n)
        obs, rewards, _, _, _ = vec.step(actions)
        for i, e in enumerate(singles):
            o, r, _, _, _ = e.step(int(actions[i]))
            assert o.tobytes() == obs[i].tobytes() and r == rewards[i]
    vec.close()


def test_evaluate_and_the_parallel_env_take_the_sub_step():
    result = fishpolo.evaluate("handcoded", 4, first_seed=7, max_steps=SHORT, substep=COARSE)
    goals = [fishpolo.run_trial(7 + k, max_steps=SHORT, substep=COARSE)["goal"] for k in range(4)]
    assert list(result["goals"]) == goals
    env = fishpolo.parallel_env(agents=["blocker"], max_steps=SHORT, substep=COARSE)
    coarse, _ = env.reset(seed=9)
    fine, _ = fishpolo.parallel_env(agents=["blocker"], max_steps=SHORT).reset(seed=9)
    assert coarse["blocker"].tobytes() == fine["blocker"].tobytes()
    action = {"blocker": np.array([8, 7])}
    coarse, *_ = env.step(action)
    fine_env = fishpolo.parallel_env(agents=["blocker"], max_steps=SHORT)
    fine_env.reset(seed=9)
    fine, *_ = fine_env.step(action)
    assert coarse["blocker"].tobytes() != fine["blocker"].tobytes()


# Not positive or finite; not dividing the 0.1 s control period; too long for the contact margin
# (a body at the speed cap would cross it in one sub-step); not a real number.
BAD_SUBSTEPS = [0.0, -0.01, math.nan, math.inf, 0.03, 0.05, "0.01", True, None]


@pytest.mark.parametrize("bad", BAD_SUBSTEPS)
def test_bad_sub_steps_raise_value_error(bad):
    with pytest.raises(ValueError):
        fishpolo.BlockerEnv(substep=bad)
    with pytest.raises(ValueError):
        fishpolo.VectorBlockerEnv(2, substep=bad)
    with pytest.raises(ValueError):
        fishpolo.parallel_env(substep=bad)
    with pytest.raises(ValueError):
        fishpolo.run_trial(1, max_steps=10, substep=bad)
    with pytest.raises(ValueError):
        fishpolo.evaluate("handcoded", 1, max_steps=10, substep=bad)
