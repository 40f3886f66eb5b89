"""Typed use of the public API: `mypy --strict` must accept it (tests/test_typing.py)."""

import numpy as np
import numpy.typing as npt

import fishpolo


def play_one_trial(seed: int) -> tuple[int, float]:
    env = fishpolo.BlockerEnv(action_type="discrete", max_steps=50, render_mode="rgb_array", width=64, height=48)
    obs, info = env.reset(seed=seed)
    first: npt.NDArray[np.float64] = obs
    trial_seed: int = info["seed"]
    steps, total = 0, 0.0
    while True:
        obs, reward, terminated, truncated, _ = env.step(2)
        steps += 1
        total += float(reward)
        if terminated or truncated:
            break
    env.close()
    return steps + 0 * first.size + 0 * trial_seed, total


def vector_step(n: int) -> npt.NDArray[np.float64]:
    envs = fishpolo.VectorBlockerEnv(n, threads=1, max_steps=20)
    obs, _ = envs.reset(seed=7)
    obs, rewards, terminated, truncated, _ = envs.step(np.full(n, 2, dtype=np.int64))
    envs.close()
    return rewards.astype(np.float64) + 0.0 * obs[:, 0]


def compare_blockers(policy_file: str, trials: int) -> float:
    policy: fishpolo.LearnedBlocker = fishpolo.load_policy(policy_file)
    learned = fishpolo.evaluate("learned", trials, policy=policy)
    handcoded = fishpolo.evaluate("handcoded", trials)
    paired = fishpolo.compare(learned, handcoded)
    difference: float = paired["difference"]
    return difference


def teams() -> list[str]:
    env = fishpolo.parallel_env(agents=["blocker"], action_types={"blocker": "role"}, max_steps=10)
    observations, _ = env.reset(seed=1)
    names = sorted(observations)
    env.close()
    return names
