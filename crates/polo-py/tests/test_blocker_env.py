"""BlockerEnv: Gymnasium's checker, equality with the Rust game, determinism, bad actions, reuse."""

import gc
import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.error import ClosedEnvironmentError, ResetNeeded
from gymnasium.utils.env_checker import check_env

import fishpolo
from rust_replay import play_beside_rust

SHORT = 300


def rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rewards = []
    for a in actions:
        obs, r, terminated, truncated, _ = env.step(a)
        out.append(obs)
        rewards.append(r)
        if terminated or truncated:
            break
    return np.array(out), np.array(rewards)


@pytest.mark.parametrize("action_type", ["discrete", "discrete_push", "continuous", "command"])
def test_check_env(action_type):
    env = fishpolo.BlockerEnv(action_type=action_type, max_steps=SHORT)
    check_env(env, skip_render_check=True)


def test_check_env_with_rendering():
    # Through gymnasium.make, so the checker also tries the other render mode ("html").
    env = gym.make("fishpolo/Blocker-v0", max_steps=SHORT, render_mode="rgb_array", width=120, height=80)
    check_env(env.unwrapped)


def test_registered_with_gymnasium():
    env = gym.make("fishpolo/Blocker-v0", max_steps=50)
    obs, _ = env.reset(seed=3)
    assert obs.shape == (fishpolo.OBSERVATION_LEN,)
    env.close()


def test_observation_layout_is_documented():
    env = fishpolo.BlockerEnv()
    assert env.observation_space.shape == (len(fishpolo.OBSERVATION_NAMES),)
    assert fishpolo.OBSERVATION_NAMES[0] == "blocker_x_m"
    assert fishpolo.OBSERVATION_NAMES[-1] == "time_fraction"
    obs, _ = env.reset(seed=1)
    # cos^2 + sin^2 of each fish's heading is 1.
    for k in range(3):
        c, s = obs[7 * k + 2], obs[7 * k + 3]
        assert math.isclose(c * c + s * s, 1.0, rel_tol=1e-12)
    assert obs[-1] == 0.0


def test_same_seed_same_trial_bit_for_bit():
    rng = np.random.default_rng(5)
    actions = rng.integers(0, 5, size=SHORT)
    a = fishpolo.BlockerEnv(max_steps=SHORT)
    b = fishpolo.BlockerEnv(max_steps=SHORT)
    obs_a, r_a = rollout(a, 1_000_000, actions)
    obs_b, r_b = rollout(b, 1_000_000, actions)
    assert obs_a.tobytes() == obs_b.tobytes()
    assert r_a.tobytes() == r_b.tobytes()
    # Reusing an environment gives the same trial again.
    obs_c, r_c = rollout(a, 1_000_000, actions)
    assert obs_a.tobytes() == obs_c.tobytes() and r_a.tobytes() == r_c.tobytes()
    obs_d, _ = rollout(a, 1_000_001, actions)
    assert obs_a.tobytes() != obs_d.tobytes()


@pytest.mark.parametrize("seed", [1_000_000, 1_000_007, 42])
def test_equals_the_rust_game(seed):
    """The env's trial is the Rust game's run_trial with a blocker playing the same actions."""
    actions = [(i // 9) % 5 for i in range(SHORT)]
    rust = fishpolo.run_trial(seed, actions=actions, max_steps=SHORT)
    rewards, info = play_beside_rust(fishpolo.BlockerEnv(max_steps=SHORT), seed, actions, rust)
    assert len(rewards) == rust["steps"]
    assert rewards.tobytes() == rust["rewards"].tobytes()
    assert info["goal"] == rust["goal"]


def test_continuous_equals_the_rust_game():
    changes = [0.5 * math.sin(0.05 * i) for i in range(SHORT)]
    rust = fishpolo.run_trial(1_000_002, changes=[c * 3 * math.pi / 4 for c in changes], max_steps=SHORT)
    env = fishpolo.BlockerEnv(action_type="continuous", max_steps=SHORT)
    env.reset(seed=1_000_002)
    rewards = []
    for c in changes:
        _, r, terminated, truncated, _ = env.step(np.array([c]))
        rewards.append(r)
        if terminated or truncated:
            break
    assert np.array(rewards).tobytes() == rust["rewards"].tobytes()


def test_a_whole_trial_to_its_end_matches_rust_and_reports_the_goal():
    # Full-length trial with FORWARD (the hand-coded interceptor's behaviour) on a held-out seed.
    seed = fishpolo.HELD_OUT_SEED_BASE
    rust = fishpolo.run_trial(seed, actions=[2] * 3000)
    env = fishpolo.BlockerEnv()
    env.reset(seed=seed)
    total, steps = 0.0, 0
    while True:
        _, r, terminated, truncated, info = env.step(2)
        total += r
        steps += 1
        if terminated or truncated:
            break
    assert steps == rust["steps"] and terminated == rust["goal"] and truncated == (not rust["goal"])
    assert info == {"steps": steps, "goal": rust["goal"], "seed": seed}
    assert total == pytest.approx(rust["total_reward"], abs=1e-9)


def test_action_repeat_sums_the_reward_of_its_control_steps():
    one = fishpolo.BlockerEnv(max_steps=SHORT)
    five = fishpolo.BlockerEnv(max_steps=SHORT, action_repeat=5)
    one.reset(seed=8)
    five.reset(seed=8)
    total = sum(one.step(1)[1] for _ in range(5))
    obs5, r5, *_ = five.step(1)
    assert r5 == pytest.approx(total, abs=1e-12)
    assert five.core.steps == 5
    assert obs5.tobytes() == one.core.observe(1).tobytes()


def test_the_push_action_pushes_and_the_heading_actions_are_the_discrete_ones():
    plain = fishpolo.BlockerEnv(max_steps=SHORT)
    push = fishpolo.BlockerEnv(action_type="discrete_push", max_steps=SHORT)
    assert push.action_space.n == 6
    headings = [(i // 9) % 5 for i in range(SHORT)]
    obs_plain, r_plain = rollout(plain, 2_000_021, headings)
    obs_push, r_push = rollout(push, 2_000_021, headings)
    assert obs_plain.tobytes() == obs_push.tobytes() and r_plain.tobytes() == r_push.tobytes()
    # Pushing plays the attacker's strategy: the blocker swims to the disk and reaches it, while the
    # heading actions keep it near the defender's blocking point, away from the disk.
    pushed, _ = rollout(push, 2_000_021, [5] * SHORT)
    distance = np.hypot(pushed[:, 0], pushed[:, 1])  # the blocker's distance to the observed disk (m)
    assert distance.min() < 0.12 < distance[0]
    assert np.hypot(obs_plain[:, 0], obs_plain[:, 1]).min() > 0.12
    assert pushed.tobytes() != obs_plain.tobytes()
    vec = fishpolo.VectorBlockerEnv(2, action_type="discrete_push", max_steps=SHORT, threads=1)
    vec.reset(seed=2_000_021)
    for k in range(1, 40):
        obs, *_ = vec.step(np.array([5, headings[k - 1]]))
        assert obs[0].tobytes() == pushed[k].tobytes()


@pytest.mark.parametrize(
    "action_type, bad",
    [
        ("discrete", 5),
        ("discrete", -1),
        ("discrete", 2.0),
        ("discrete", float("nan")),
        ("discrete", np.array([1, 2])),
        ("discrete", "2"),
        ("discrete", True),
        ("discrete_push", 6),
        ("discrete_push", -1),
        ("discrete_push", 5.0),
        ("continuous", np.array([1.5])),
        ("continuous", np.array([float("nan")])),
        ("continuous", np.array([0.1, 0.2])),
        ("continuous", np.array([[0.1]])),
        ("command", np.array([16, 7])),
        ("command", np.array([3, 15])),
        ("command", np.array([-1, 7])),
        ("command", np.array([3.0, 7.0])),
        ("command", np.array([3, 7, 1])),
        # Beyond the native int64 range: ValueError like any out-of-range action, not OverflowError.
        ("discrete", 2**70),
        ("discrete", np.uint64(2**64 - 1)),
        ("discrete", np.array([[2]])),  # a discrete action is a scalar or shape (1,)
        ("command", np.array([2**64 - 1, 7], dtype=np.uint64)),
        # A heading change is a real number, not a string, a boolean or a complex number (whose
        # imaginary part numpy would drop).
        ("continuous", "0.5"),
        ("continuous", True),
        ("continuous", np.array([0.5 + 0.5j])),
        ("continuous", np.array([0.5], dtype=object)),
        ("continuous", None),
    ],
)
def test_bad_actions_raise_value_error_and_change_nothing(action_type, bad):
    env = fishpolo.BlockerEnv(action_type=action_type, max_steps=SHORT)
    obs, _ = env.reset(seed=4)
    with pytest.raises(ValueError):
        env.step(bad)
    assert env.core.steps == 0
    assert env.core.observe(1).tobytes() == obs.tobytes()
    env.step(env.action_space.sample())  # still usable


def test_bad_settings_raise():
    with pytest.raises(ValueError):
        fishpolo.BlockerEnv(action_type="joystick")
    with pytest.raises(ValueError):
        fishpolo.BlockerEnv(reward={"no_such_term": 1.0})
    with pytest.raises(ValueError):
        fishpolo.BlockerEnv(reward={"goal": float("nan")})
    with pytest.raises(ValueError):
        fishpolo.BlockerEnv(action_repeat=0)
    with pytest.raises(ValueError):
        fishpolo.BlockerEnv(render_mode="human")
    with pytest.raises(ValueError):
        fishpolo.BlockerEnv(heading_reference="north")
    # Frame sizes are checked when the environment is made, not at the first render.
    for width, height in ((0, 320), (480, -1), (4.5, 320), (True, 320), (480, 4097), ("480", 320)):
        with pytest.raises(ValueError):
            fishpolo.BlockerEnv(render_mode="rgb_array", width=width, height=height)
    with pytest.raises(ValueError):
        fishpolo.parallel_env(render_mode="rgb_array", width=0)
    # A scripted trial's heading changes are checked like the environment's continuous actions.
    for bad in (float("nan"), float("inf"), 10.0):
        with pytest.raises(ValueError):
            fishpolo.run_trial(1, changes=[0.0, bad], max_steps=SHORT)


def test_integer_settings_seeds_and_reward_values_are_checked():
    # Out of range, booleans and floats raise ValueError naming the setting (no OverflowError, no
    # silent True == 1).
    for bad in (-1, 0, 2**32, True, 2.5, None):
        with pytest.raises(ValueError, match="max_steps"):
            fishpolo.BlockerEnv(max_steps=bad)
    for bad in (-1, 0, 2**32, True, 1.5):
        with pytest.raises(ValueError, match="action_repeat"):
            fishpolo.BlockerEnv(action_repeat=bad)
    with pytest.raises(ValueError, match="goal"):
        fishpolo.BlockerEnv(reward={"goal": True})
    env = fishpolo.BlockerEnv(max_steps=SHORT)
    for bad in (-1, 2**64, True, 1.5, "3"):
        with pytest.raises(ValueError, match="seed"):
            env.reset(seed=bad)
    # numpy integers and the whole u64 range are seeds.
    assert env.reset(seed=np.int64(3))[0].tobytes() == env.reset(seed=3)[0].tobytes()
    assert env.reset(seed=2**64 - 1)[1]["seed"] == 2**64 - 1


def test_render_before_reset_needs_reset():
    # Before the first reset there is no trial to draw (the native game sits on a trial never asked for).
    for mode in ("rgb_array", "html"):
        env = fishpolo.BlockerEnv(render_mode=mode, width=32, height=32)
        with pytest.raises(ResetNeeded):
            env.render()
        env.reset(seed=0)
        assert env.render() is not None


def test_reward_overrides_change_the_reward():
    plain = fishpolo.BlockerEnv(max_steps=SHORT)
    harsher = fishpolo.BlockerEnv(max_steps=SHORT, reward={"defender_holds_disk": -1.0})
    silent = fishpolo.BlockerEnv(max_steps=SHORT, reward={
        "cross_between": 0.0, "defender_turned_away": 0.0, "defender_holds_disk": 0.0, "goal": 0.0,
        "blocker_touches_disk": 0.0})
    _, r_plain = rollout(plain, 9, [2] * SHORT)
    _, r_harsher = rollout(harsher, 9, [2] * SHORT)
    _, r_silent = rollout(silent, 9, [2] * SHORT)
    assert np.any(np.asarray(r_plain) != 0.0)
    assert not np.array_equal(r_plain, r_harsher)
    # The per-step reward is the game's reward terms only (approach shaping is a learner's own): with
    # every term off it is zero.
    assert np.all(np.asarray(r_silent) == 0.0)


def test_step_after_the_end_needs_reset_then_reuse_and_close():
    env = fishpolo.BlockerEnv(max_steps=20)
    with pytest.raises(ResetNeeded):
        env.step(2)
    env.reset(seed=1)
    for _ in range(20):
        _, _, terminated, truncated, _ = env.step(2)
    assert truncated and not terminated
    with pytest.raises(ResetNeeded):
        env.step(2)
    obs, _ = env.reset(seed=1)
    assert env.core.steps == 0 and obs[-1] == 0.0
    env.step(0)
    env.close()
    env.close()
    with pytest.raises(ClosedEnvironmentError):
        env.reset(seed=1)
    with pytest.raises(ClosedEnvironmentError):
        env.step(2)


def test_terminated_at_a_goal_then_reusable():
    # No defender: the attacker scores well within the limit on this seed.
    env = fishpolo.BlockerEnv(defender=False, noise=False)
    env.reset(seed=1_000_000)
    for _ in range(3000):
        _, r, terminated, truncated, info = env.step(2)
        if terminated or truncated:
            break
    assert terminated and info["goal"] and r > 0.0
    env.reset(seed=1_000_000)
    assert not env.core.done


def test_unseeded_resets_are_reproducible():
    a = fishpolo.BlockerEnv(max_steps=SHORT)
    b = fishpolo.BlockerEnv(max_steps=SHORT)
    assert a.reset()[1]["seed"] == b.reset()[1]["seed"]
    assert a.reset()[0].tobytes() == b.reset()[0].tobytes()


def test_rgb_array_frames():
    env = fishpolo.BlockerEnv(render_mode="rgb_array", width=160, height=100, max_steps=SHORT)
    env.reset(seed=2)
    frame = env.render()
    assert frame.shape == (100, 160, 3) and frame.dtype == np.uint8
    # The three fish colours appear: red attacker, blue blocker, green defender.
    pixels = frame.reshape(-1, 3).astype(int)
    assert np.any((pixels[:, 0] > 180) & (pixels[:, 1] < 100))
    assert np.any((pixels[:, 2] > 180) & (pixels[:, 0] < 80))
    assert np.any((pixels[:, 1] > 130) & (pixels[:, 0] < 80) & (pixels[:, 2] < 100))
    for _ in range(30):
        env.step(0)
    assert not np.array_equal(env.render(), frame)
    with pytest.raises(ValueError):
        env.core.render_rgb(0, 10)


def test_video_wrapper_collects_frames(tmp_path):
    from gymnasium.wrappers import RenderCollection

    env = RenderCollection(fishpolo.BlockerEnv(render_mode="rgb_array", width=64, height=48, max_steps=10))
    env.reset(seed=0)
    for _ in range(10):
        env.step(2)
    frames = env.render()
    assert len(frames) == 11 and frames[0].shape == (48, 64, 3)


def test_html_replay_page():
    env = fishpolo.BlockerEnv(render_mode="html", max_steps=40)
    env.reset(seed=3)
    for _ in range(40):
        env.step(2)
    page = env.render()
    assert page.lstrip().lower().startswith("<!doctype html")
    assert "data-frames-drawn" in page
    plain = fishpolo.BlockerEnv(render_mode=None)
    plain.reset(seed=0)
    assert plain.render() is None
    with pytest.raises(ValueError):
        plain.core.render_html()


def test_record_video_writes_one_mp4_per_episode_with_every_frame(tmp_path):
    import imageio  # moviepy's reader, pinned with it in requirements-test.txt
    from gymnasium.wrappers import RecordVideo

    steps = 30
    env = RecordVideo(
        gym.make("fishpolo/Blocker-v0", render_mode="rgb_array", max_steps=steps, width=160, height=96),
        str(tmp_path / "videos"),  # a new folder: RecordVideo warns when it overwrites one
        episode_trigger=lambda episode: True,
    )
    for episode in range(2):
        env.reset(seed=episode)
        done = False
        while not done:
            _, _, terminated, truncated, _ = env.step(2)
            done = terminated or truncated
    env.close()
    videos = sorted((tmp_path / "videos").glob("*.mp4"))
    assert [v.name for v in videos] == ["rl-video-episode-0.mp4", "rl-video-episode-1.mp4"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)  # imageio's ffmpeg pipes are left to the collector
        with imageio.get_reader(str(videos[0]), "ffmpeg") as reader:
            # Not `list(reader)`: the reader's length is an estimate, and list() would allocate by it.
            frames = np.stack([frame for frame in reader.iter_data()])
        gc.collect()
    # The reset frame and one per step, at the frame size asked for; the tank is not one flat colour.
    assert frames.shape == (steps + 1, 96, 160, 3)
    assert frames.std() > 5.0
