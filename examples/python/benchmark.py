"""Throughput of fishpolo's Python environments (a benchmark, not a test).

    python examples/python/benchmark.py [--substep 0.02]

Measures, on the default game (3000-step trials, noise on, FORWARD actions): the Rust game's own rate
(``fishpolo.run_trial``), single ``BlockerEnv.step`` calls, and ``VectorBlockerEnv(256)`` with 1 and 2
threads. Each figure is given per second of wall time and per second of CPU time of this process
(``time.process_time``, all its threads). On an idle machine the two agree (for 2 threads, CPU time
runs twice as fast as the wall clock); on a shared, overloaded one the wall-time figures measure the
machine's load, and the CPU-time ones what the code costs: steps per CPU-second is the one-core rate,
and twice it bounds what two idle cores give. The load average is printed beside them.
``--substep S`` measures the worlds with the physics sub-step S (s) instead of the calibrated 0.01.
"""

import argparse
import os
import time

import numpy as np

import fishpolo


def timed(fn):
    wall, cpu = time.perf_counter(), time.process_time()
    count = fn()
    return count / (time.perf_counter() - wall), count / (time.process_time() - cpu)


def best_of(runs, fn):
    results = [timed(fn) for _ in range(runs)]
    return max(r[0] for r in results), max(r[1] for r in results)


def single(substep, steps=30_000):
    env = fishpolo.BlockerEnv(substep=substep)
    env.reset(seed=1_000_000)

    def run():
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(2)
            if terminated or truncated:
                env.reset()
        return steps

    return run


def vector(threads, substep, n=256, steps=200):
    env = fishpolo.VectorBlockerEnv(n, threads=threads, substep=substep)
    env.reset(seed=0)
    actions = np.full(n, 2, dtype=np.int64)

    def run():
        for _ in range(steps):
            env.step(actions)
        return n * steps

    return run


def rust_game(substep):
    return lambda: fishpolo.run_trial(1_000_000, blocker="handcoded", substep=substep)["steps"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--substep", type=float, default=0.01, help="physics sub-step (s) [default: 0.01]")
    substep = parser.parse_args().substep
    print(f"load average before: {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores), sub-step {substep} s")
    rows = [
        ("Rust game (run_trial, hand-coded blocker), control steps", best_of(5, rust_game(substep))),
        ("BlockerEnv.step, steps", best_of(3, single(substep))),
        ("VectorBlockerEnv(256), 1 thread, env-steps", best_of(3, vector(1, substep))),
        ("VectorBlockerEnv(256), 2 threads, env-steps", best_of(3, vector(2, substep))),
    ]
    for name, (wall, cpu) in rows:
        print(f"{name}: {wall:,.0f} per wall-second, {cpu:,.0f} per CPU-second")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
