"""Throughput of fishpolo's Python environments (a benchmark, not a test).

    python examples/python/benchmark.py

Prints, for the default game (3000-step trials, noise on, FORWARD actions): the Rust game's own cost per
control step (``fishpolo.run_trial``), single ``BlockerEnv.step`` calls per second, and
``VectorBlockerEnv(256)`` env-steps per second with 1 and 2 threads. The machine's load average is
printed too: on a shared machine the figures scale with what else runs.
"""

import os
import time

import numpy as np

import fishpolo


def best_of(runs, fn):
    return max(fn() for _ in range(runs))


def single(steps=30_000):
    env = fishpolo.BlockerEnv()
    env.reset(seed=1_000_000)
    start = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(2)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - start)


def vector(threads, n=256, steps=200):
    env = fishpolo.VectorBlockerEnv(n, threads=threads)
    env.reset(seed=0)
    actions = np.full(n, 2, dtype=np.int64)
    start = time.perf_counter()
    for _ in range(steps):
        env.step(actions)
    return n * steps / (time.perf_counter() - start)


def rust_game():
    start = time.perf_counter()
    report = fishpolo.run_trial(1_000_000, blocker="handcoded", defender=True)
    return report["steps"] / (time.perf_counter() - start)


def main():
    print(f"load average before: {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores)")
    print(f"Rust game (run_trial, hand-coded blocker): {best_of(5, rust_game):,.0f} control steps/s")
    print(f"BlockerEnv.step: {best_of(3, single):,.0f} steps/s")
    for threads in (1, 2):
        print(f"VectorBlockerEnv(256), {threads} thread(s): {best_of(3, lambda: vector(threads)):,.0f} env-steps/s")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
