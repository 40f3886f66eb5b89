"""Shared by the tests: a BlockerEnv played beside the Rust game's own trial."""

import numpy as np


def play_beside_rust(env, seed, actions, rust):
    """Plays `actions` in `env` from `reset(seed=seed)`, checking before each step that the observed
    poses are the Rust trial's `rust` (a `fishpolo.run_trial` result) bit for bit, until the trial
    ends. Returns the rewards as a float64 array and the last step's info."""
    env.reset(seed=seed)
    rewards, info = [], {}
    for i, a in enumerate(actions):
        assert env.core.observed_poses().tobytes() == rust["observed"][i].tobytes(), f"step {i}"
        _, r, terminated, truncated, info = env.step(a)
        rewards.append(r)
        if terminated or truncated:
            break
    return np.array(rewards), info
