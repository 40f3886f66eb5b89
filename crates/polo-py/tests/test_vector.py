"""VectorBlockerEnv: same trials as single environments, autoreset seeds, bad actions."""

import copy
import json
import os
import subprocess
import sys
import textwrap

import gymnasium
import numpy as np
import pytest
from gymnasium.error import ClosedEnvironmentError
from gymnasium.vector import AutoresetMode

import fishpolo


def test_vector_equals_single_envs_and_autoresets():
    n, steps = 6, 40
    vec = fishpolo.VectorBlockerEnv(n, max_steps=25, threads=2)
    obs, info = vec.reset(seed=100)
    assert obs.shape == (n, fishpolo.OBSERVATION_LEN)
    assert list(info["seed"]) == [100 + i for i in range(n)]
    singles = [fishpolo.BlockerEnv(max_steps=25) for _ in range(n)]
    single_obs = [e.reset(seed=100 + i)[0] for i, e in enumerate(singles)]
    episodes = [0] * n
    rng = np.random.default_rng(1)
    for _ in range(steps):
        actions = rng.integers(0, 5, size=n)
        obs, rewards, terminated, truncated, infos = vec.step(actions)
        for i, e in enumerate(singles):
            o, r, te, tr, _ = e.step(int(actions[i]))
            assert r == rewards[i] and te == terminated[i] and tr == truncated[i]
            if te or tr:
                assert infos["_final_obs"][i]
                assert infos["final_obs"][i].tobytes() == o.tobytes()
                episodes[i] += 1
                o, _ = e.reset(seed=100 + i + episodes[i] * n)
            assert obs[i].tobytes() == o.tobytes()
    assert all(k >= 1 for k in episodes)


def test_next_step_autoreset_resets_in_the_following_step():
    n, steps = 5, 60
    vec = fishpolo.VectorBlockerEnv(n, max_steps=20, threads=2, autoreset_mode=AutoresetMode.NEXT_STEP)
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert fishpolo.VectorBlockerEnv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    obs, _ = vec.reset(seed=300)
    singles = [fishpolo.BlockerEnv(max_steps=20) for _ in range(n)]
    for i, e in enumerate(singles):
        assert obs[i].tobytes() == e.reset(seed=300 + i)[0].tobytes()
    episodes, pending, resets = [0] * n, [False] * n, 0
    rng = np.random.default_rng(2)
    for _ in range(steps):
        actions = rng.integers(0, 5, size=n)
        obs, rewards, terminated, truncated, infos = vec.step(actions)
        assert infos == {}
        for i, e in enumerate(singles):
            if pending[i]:
                # The action is ignored; the world starts trial k + 1 (seed 300 + i + k * n).
                episodes[i] += 1
                o, _ = e.reset(seed=300 + i + episodes[i] * n)
                r, te, tr = 0.0, False, False
                pending[i] = False
                resets += 1
            else:
                o, r, te, tr, _ = e.step(int(actions[i]))
                pending[i] = te or tr
            assert (rewards[i], terminated[i], truncated[i]) == (r, te, tr)
            assert obs[i].tobytes() == o.tobytes()
    assert resets >= n


def test_next_step_autoreset_works_under_gymnasiums_vector_wrappers():
    from gymnasium.wrappers.vector import NormalizeObservation, RecordEpisodeStatistics

    with pytest.raises(ValueError):
        NormalizeObservation(fishpolo.VectorBlockerEnv(2, max_steps=10))  # same-step: refused by Gymnasium
    env = RecordEpisodeStatistics(
        NormalizeObservation(fishpolo.VectorBlockerEnv(3, max_steps=10, autoreset_mode="NextStep"))
    )
    env.reset(seed=5)
    lengths = []
    for _ in range(12):
        _, _, terminated, truncated, infos = env.step(np.full(3, 2))
        if "episode" in infos:
            lengths += [int(k) for k, done in zip(infos["episode"]["l"], infos["_episode"]) if done]
    # Every world's first trial is cut at its 10-step limit, unless it scored before.
    assert len(lengths) == 3 and all(1 <= k <= 10 for k in lengths)


def test_a_copy_taken_while_a_reset_is_due_continues_identically():
    import copy

    vec = fishpolo.VectorBlockerEnv(2, max_steps=6, threads=1, autoreset_mode=AutoresetMode.NEXT_STEP)
    vec.reset(seed=9)
    for _ in range(6):
        _, _, terminated, truncated, _ = vec.step(np.full(2, 2))
    assert (terminated | truncated).all()
    twin = copy.deepcopy(vec)
    a, b = vec.step(np.full(2, 1)), twin.step(np.full(2, 3))  # the reset step ignores the actions
    assert a[0].tobytes() == b[0].tobytes() and a[1].tolist() == b[1].tolist() == [0.0, 0.0]
    for _ in range(4):
        a, b = vec.step(np.full(2, 4)), twin.step(np.full(2, 4))
        assert a[0].tobytes() == b[0].tobytes() and a[1].tolist() == b[1].tolist()


@pytest.mark.parametrize("mode", ["next_step", "disabled", True, None, 3])
def test_unknown_autoreset_modes_raise_value_error(mode):
    with pytest.raises(ValueError):
        fishpolo.VectorBlockerEnv(2, autoreset_mode=mode)
    with pytest.raises(ValueError):
        fishpolo._core.VectorCore(2, autoreset="Disabled")


def test_disabled_autoreset_waits_for_reset_mask_and_plays_the_next_trials():
    n = 4
    vec = fishpolo.VectorBlockerEnv(n, max_steps=15, threads=2, autoreset_mode=AutoresetMode.DISABLED)
    assert vec.metadata["autoreset_mode"] == AutoresetMode.DISABLED
    obs, _ = vec.reset(seed=40)
    singles = [fishpolo.BlockerEnv(max_steps=15) for _ in range(n)]
    for i, e in enumerate(singles):
        e.reset(seed=40 + i)
    episodes = [0] * n
    rng = np.random.default_rng(5)
    for _ in range(50):
        actions = rng.integers(0, 5, size=n)
        obs, rewards, terminated, truncated, infos = vec.step(actions)
        assert infos == {}
        for i, e in enumerate(singles):
            o, r, te, tr, _ = e.step(int(actions[i]))
            assert obs[i].tobytes() == o.tobytes() and (rewards[i], terminated[i], truncated[i]) == (r, te, tr)
        done = terminated | truncated
        if done.any():
            # Gymnasium's DISABLED loop: reset exactly the ended worlds; each starts its next trial.
            before = obs.copy()
            obs, info = vec.reset(options={"reset_mask": done})
            for i in np.flatnonzero(done):
                episodes[i] += 1
                o, _ = singles[i].reset(seed=40 + i + episodes[i] * n)
                assert obs[i].tobytes() == o.tobytes()
                assert info["seed"][i] == 40 + i + episodes[i] * n
            for i in np.flatnonzero(~done):
                assert obs[i].tobytes() == before[i].tobytes()  # untouched, mid-trial
    assert sum(episodes) >= n


def test_disabled_autoreset_refuses_to_step_an_ended_world_and_moves_none():
    vec = fishpolo.VectorBlockerEnv(2, max_steps=3, threads=1, autoreset_mode="Disabled")
    vec.reset(seed=1)
    for _ in range(3):
        obs, _, _, truncated, _ = vec.step(np.full(2, 2))
    assert truncated.all()
    twin = copy.deepcopy(vec)
    with pytest.raises(ValueError, match="world 0's trial has ended"):
        vec.step(np.full(2, 2))
    both = {"reset_mask": np.array([True, True])}
    a, b = vec.reset(options=dict(both)), twin.reset(options=dict(both))
    assert a[0].tobytes() == b[0].tobytes() and a[1]["seed"].tolist() == b[1]["seed"].tolist() == [3, 4]
    assert vec.step(np.full(2, 1))[0].tobytes() == twin.step(np.full(2, 1))[0].tobytes()
    # Resetting one ended world leaves the other ended, and a step still refuses.
    for _ in range(2):
        obs, _, _, truncated, _ = vec.step(np.full(2, 2))
    assert truncated.all()
    after, _ = vec.reset(options={"reset_mask": np.array([False, True])})
    assert after[0].tobytes() == obs[0].tobytes()
    with pytest.raises(ValueError, match="world 0"):
        vec.step(np.full(2, 2))


def test_reset_mask_with_a_seed_restarts_the_masked_worlds_there():
    n = 3
    vec = fishpolo.VectorBlockerEnv(n, max_steps=8, threads=1, autoreset_mode=AutoresetMode.NEXT_STEP)
    vec.reset(seed=10)
    for _ in range(2):
        vec.step(np.full(n, 2))
    mask = np.array([True, False, True])
    obs, info = vec.reset(seed=500, options={"reset_mask": mask})
    assert info["seed"].tolist() == [500, 11, 502]
    assert obs[0].tobytes() == fishpolo.BlockerEnv(max_steps=8).reset(seed=500)[0].tobytes()
    # World 2's count restarts at 502: after its trial ends, its next trial is 502 + 3.
    for _ in range(9):
        vec.step(np.full(n, 2))
    assert vec._core.seeds()[2] == 505
    # In same-step mode a mask resets running worlds too.
    same = fishpolo.VectorBlockerEnv(2, max_steps=50, threads=1)
    same.reset(seed=7)
    same.step(np.full(2, 2))
    obs, info = same.reset(options={"reset_mask": np.array([False, True])})
    assert info["seed"].tolist() == [7, 8 + 2]


@pytest.mark.parametrize(
    "mask, error",
    [
        ([True, False], TypeError),  # not a numpy array
        (np.array([1, 0]), TypeError),  # not bool
        (np.array([True]), ValueError),  # wrong shape
        (np.array([False, False]), ValueError),  # nobody to reset
    ],
)
def test_bad_reset_masks_raise(mask, error):
    vec = fishpolo.VectorBlockerEnv(2, max_steps=5, autoreset_mode=AutoresetMode.DISABLED)
    vec.reset(seed=0)
    with pytest.raises(error):
        vec.reset(options={"reset_mask": mask})
    with pytest.raises(ValueError):
        vec._core.reset_worlds(np.array([True, False, True]))


def test_make_vec_passes_the_autoreset_mode():
    env = gymnasium.make_vec(
        "fishpolo/Blocker-v0",
        num_envs=2,
        vectorization_mode="vector_entry_point",
        autoreset_mode=AutoresetMode.NEXT_STEP,  # a custom vector env takes its settings as kwargs
    )
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP


def test_make_vec_builds_the_native_vector_env_and_matches_gymnasiums_sync_form():
    native = gymnasium.make_vec(
        "fishpolo/Blocker-v0", num_envs=3, vectorization_mode="vector_entry_point", max_steps=30, threads=1
    )
    assert isinstance(native, fishpolo.VectorBlockerEnv) and native.num_envs == 3
    sync = gymnasium.make_vec("fishpolo/Blocker-v0", num_envs=3, vectorization_mode="sync", max_steps=30)
    # Both seed world i with seed + i; they agree until a trial ends (their autoreset modes differ).
    obs_native, _ = native.reset(seed=40)
    obs_sync, _ = sync.reset(seed=40)
    assert obs_native.tobytes() == obs_sync.tobytes()
    rng = np.random.default_rng(8)
    for _ in range(29):
        actions = rng.integers(0, 5, size=3)
        obs_native, r_native, *_ = native.step(actions)
        obs_sync, r_sync, *_ = sync.step(actions)
        assert obs_native.tobytes() == obs_sync.tobytes()
        assert r_native.tolist() == r_sync.tolist()
    native.close()
    sync.close()


def test_thread_count_does_not_change_results():
    results = []
    for threads in (1, 2):
        vec = fishpolo.VectorBlockerEnv(64, max_steps=50, threads=threads)
        vec.reset(seed=7)
        rng = np.random.default_rng(3)
        total = []
        for _ in range(60):
            obs, r, *_ = vec.step(rng.integers(0, 5, size=64))
            total.append(obs.copy())
            total.append(r.copy())
        results.append(np.concatenate([t.ravel() for t in total]).tobytes())
    assert results[0] == results[1]


def test_blocks_of_worlds_over_threads_do_not_change_any_output():
    # 70 worlds: blocks of 8 do not divide them, and 3 threads share them unevenly.
    results = []
    for threads in (1, 2, 3):
        vec = fishpolo.VectorBlockerEnv(70, max_steps=40, threads=threads)
        vec.reset(seed=11)
        rng = np.random.default_rng(5)
        parts = []
        for _ in range(90):
            obs, r, terminated, truncated, infos = vec.step(rng.integers(0, 5, size=70))
            parts += [obs.ravel(), r, terminated.astype(np.float64), truncated.astype(np.float64)]
            if "final_obs" in infos:
                parts += [infos["final_obs"][i] for i in np.flatnonzero(infos["_final_obs"])]
        results.append(np.concatenate(parts).tobytes())
    assert results[0] == results[1] == results[2]


@pytest.mark.parametrize(
    "action_type, bad",
    [
        ("discrete", np.array([0, 1, 2])),
        ("discrete", np.array([0, 1, 2, 5])),
        ("discrete", np.array([0.0, 1.0, 2.0, 3.0])),
        ("discrete_push", np.array([0, 1, 5, 6])),
        ("discrete_push", np.array([-1, 1, 5, 0])),
        ("continuous", np.array([0.0, 0.1, np.nan, 0.0])),
        ("continuous", np.array([0.0, 0.1, 2.0, 0.0])),
        ("continuous", np.array([0, 1, 0, 0])),
        ("command", np.array([[1, 7], [1, 7], [1, 7], [16, 7]])),
        ("command", np.array([1, 7, 1, 7])),
    ],
)
def test_bad_vector_actions_raise_and_change_nothing(action_type, bad):
    vec = fishpolo.VectorBlockerEnv(4, action_type=action_type, max_steps=50)
    obs, _ = vec.reset(seed=1)
    with pytest.raises(ValueError):
        vec.step(bad)
    good = vec.action_space.sample()
    obs2, *_ = vec.step(good)
    assert obs2.shape == obs.shape
    fresh = fishpolo.VectorBlockerEnv(4, action_type=action_type, max_steps=50)
    fresh.reset(seed=1)
    assert fresh.step(good)[0].tobytes() == obs2.tobytes()


def test_bad_vector_settings():
    with pytest.raises(ValueError):
        fishpolo.VectorBlockerEnv(0)
    with pytest.raises(ValueError):
        fishpolo.VectorBlockerEnv(2, action_type="joystick")
    # Too many worlds, or a count that is not an integer, fails before any memory is taken.
    for count in (-1, fishpolo.MAX_VECTOR_WORLDS + 1, 10**9, 2.5, True, "4"):
        with pytest.raises(ValueError):
            fishpolo.VectorBlockerEnv(count)
    for threads in (-1, 1.5, None):
        with pytest.raises(ValueError):
            fishpolo.VectorBlockerEnv(2, threads=threads)
    # The native class checks the count itself too.
    with pytest.raises(ValueError, match="at most"):
        fishpolo._core.VectorCore(fishpolo.MAX_VECTOR_WORLDS + 1)
    vec = fishpolo.VectorBlockerEnv(2)
    for seeds in ([1], [1, 2, 3], [1, -2], [True, 2], [1.5, 2], "12", 2.0):
        with pytest.raises(ValueError):
            vec.reset(seed=seeds)
    with pytest.raises(ValueError):
        vec.reset(seed=-1)
    with pytest.raises(ValueError, match="one seed"):
        vec._core.reset_worlds(np.array([True, True]), [1])


def test_a_seed_list_gives_each_world_its_own_trials():
    n, seeds = 3, [70, 2**64 - 1, 5]
    vec = fishpolo.VectorBlockerEnv(n, max_steps=6, threads=1)
    obs, info = vec.reset(seed=seeds)
    assert info["seed"].tolist() == seeds
    for i, s in enumerate(seeds):
        assert obs[i].tobytes() == fishpolo.BlockerEnv(max_steps=6).reset(seed=s)[0].tobytes()
    for _ in range(6):
        vec.step(np.full(n, 2))
    # Trial k of world i is seeds[i] + k * N (modulo 2**64).
    assert vec._core.seeds() == [(s + n) % 2**64 for s in seeds]
    # None: that world starts its next trial; with a mask only the masked worlds move.
    obs, info = vec.reset(seed=[None, 9, 11], options={"reset_mask": np.array([True, True, False])})
    assert info["seed"].tolist() == [70 + 2 * n, 9, 5 + n]
    # Gymnasium's own sync vector env takes the same list (seed i for env i).
    sync = gymnasium.make_vec("fishpolo/Blocker-v0", num_envs=n, vectorization_mode="sync", max_steps=6)
    native = fishpolo.VectorBlockerEnv(n, max_steps=6, threads=1)
    assert sync.reset(seed=[3, 1, 4])[0].tobytes() == native.reset(seed=[3, 1, 4])[0].tobytes()


def test_vector_seeds_must_not_wrap_and_settings_are_integers():
    vec = fishpolo.VectorBlockerEnv(3, max_steps=20)
    # World i plays seed + i: the last world's seed must not pass 2**64 - 1 (it wrapped to 0 and 1).
    for seed in (2**64 - 1, 2**64 - 2, 2**64, True):
        with pytest.raises(ValueError):
            vec.reset(seed=seed)
    _, info = vec.reset(seed=2**64 - 3)
    assert info["seed"].tolist() == [2**64 - 3, 2**64 - 2, 2**64 - 1]
    with pytest.raises(ValueError, match="passes"):
        fishpolo._core.VectorCore(3).reset(2**64 - 1)
    for bad in (-1, 0, 2**32, True, 2.5):
        with pytest.raises(ValueError, match="max_steps"):
            fishpolo.VectorBlockerEnv(2, max_steps=bad)


def test_a_closed_vector_env_refuses_to_step_or_reset():
    vec = fishpolo.VectorBlockerEnv(2, max_steps=20)
    vec.reset(seed=0)
    vec.close()
    vec.close()
    with pytest.raises(ClosedEnvironmentError):
        vec.step(np.array([0, 1]))
    with pytest.raises(ClosedEnvironmentError):
        vec.reset(seed=0)


_REFUSED_THREADS_SCRIPT = textwrap.dedent("""
    import json
    import resource
    import numpy as np
    import fishpolo

    # Every thread asks for a stack of RUST_MIN_STACK bytes; with the address space capped a few GiB
    # above what the process holds, the system refuses all or most of them while small allocations
    # still succeed.
    size_kb = next(int(line.split()[1]) for line in open("/proc/self/status") if line.startswith("VmSize"))
    limit = (size_kb + 1024 * 1024) * 1024
    resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))
    n = 16 * 64
    vec = fishpolo.VectorBlockerEnv(n, threads=64, max_steps=5)
    vec.reset(seed=3)
    obs, rewards, *_ = vec.step(np.full(n, 2, dtype=np.int64))
    row = fishpolo.evaluate("none", 40, threads=2000, max_steps=200)
    print(json.dumps({"obs": obs.tolist(), "rewards": rewards.tolist(), "goals": [bool(g) for g in row["goals"]]}))
""")


@pytest.mark.parametrize("stack", [1 << 40, 256 << 20], ids=["every-thread-refused", "some-refused"])
def test_threads_the_system_refuses_to_start_do_not_panic(stack):
    # The vector step goes on with the threads that started (the calling one at least) and the
    # evaluation plays the refused workers' trials on the calling thread, with the results of a run
    # whose threads all started, where both used to panic ("failed to spawn thread").
    env = dict(os.environ, RUST_MIN_STACK=str(stack))
    done = subprocess.run([sys.executable, "-c", _REFUSED_THREADS_SCRIPT], capture_output=True,
                          text=True, timeout=300, env=env)
    assert done.returncode == 0, done.stderr[-2000:]
    got = json.loads(done.stdout)
    n = 16 * 64
    vec = fishpolo.VectorBlockerEnv(n, threads=1, max_steps=5)
    vec.reset(seed=3)
    obs, rewards, *_ = vec.step(np.full(n, 2, dtype=np.int64))
    assert np.array_equal(np.array(got["obs"], dtype=obs.dtype), obs)
    assert np.array_equal(np.array(got["rewards"], dtype=rewards.dtype), rewards)
    row = fishpolo.evaluate("none", 40, threads=1, max_steps=200)
    assert got["goals"] == [bool(g) for g in row["goals"]]
