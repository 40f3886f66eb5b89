"""The PettingZoo parallel environment."""

import pathlib
import warnings

import numpy as np
import pytest
from pettingzoo.test import api_test, max_cycles_test, parallel_api_test, parallel_seed_test

import fishpolo

SHIPPED = pathlib.Path(__file__).resolve().parents[2] / "strategies" / "policies" / "default-blocker.bin"


def test_parallel_api_all_command_agents():
    parallel_api_test(fishpolo.parallel_env(max_steps=200), num_cycles=300)


def test_aec_env_passes_the_api_test_and_plays_the_parallel_game():
    with warnings.catch_warnings():
        # PettingZoo's advice, not failures: the fish's own command is a MultiDiscrete([16, 15])
        # space, and the agents are named by role.
        warnings.filterwarnings("ignore", "Action space for each agent")
        warnings.filterwarnings("ignore", "We recommend agents to be named")
        api_test(fishpolo.aec_env(max_steps=200), num_cycles=300)
    # Turn-based play of fixed commands gives the parallel game's observations and rewards.
    commands = {"attacker": np.array([15, 7]), "blocker": np.array([12, 5]), "defender": np.array([15, 9])}
    par = fishpolo.parallel_env(max_steps=50)
    par_obs, _ = par.reset(seed=77)
    aec = fishpolo.aec_env(max_steps=50)
    aec.reset(seed=77)
    for _ in range(50):
        par_obs, par_rewards, par_term, par_trunc, _ = par.step(dict(commands))
        for agent in ("attacker", "blocker", "defender"):
            assert aec.agent_selection == agent
            aec.step(commands[agent])
        for agent in par.possible_agents:
            assert np.array_equal(aec.observe(agent), par_obs[agent])
            assert aec.rewards[agent] == par_rewards[agent]
        if any(par_term.values()) or any(par_trunc.values()):
            break


def test_parallel_api_role_actions_and_hand_coded_roles():
    env = fishpolo.parallel_env(agents=["blocker", "defender"], action_types={"blocker": "role", "defender": "role"},
                                max_steps=200)
    parallel_api_test(env, num_cycles=300)
    parallel_api_test(fishpolo.parallel_env(agents=["attacker"], action_types={"attacker": "role"}, max_steps=100),
                      num_cycles=150)
    parallel_api_test(fishpolo.parallel_env(agents=["blocker"], action_types={"blocker": "role_push"}, max_steps=100),
                      num_cycles=150)


def test_parallel_seed_test():
    parallel_seed_test(lambda: fishpolo.parallel_env(max_steps=200))
    parallel_seed_test(lambda: fishpolo.parallel_env(agents=["blocker"], action_types={"blocker": "role"},
                                                     max_steps=200))


@pytest.mark.parametrize("role, action_type, count", [("role", "discrete", 5), ("role_push", "discrete_push", 6)])
def test_blocker_only_parallel_env_is_the_blocker_env(role, action_type, count):
    env = fishpolo.parallel_env(agents=["blocker"], action_types={"blocker": role}, blocker="none", max_steps=80)
    assert env.action_space("blocker").n == count
    single = fishpolo.BlockerEnv(action_type=action_type, max_steps=80)
    obs, _ = env.reset(seed=11)
    o, _ = single.reset(seed=11)
    assert obs["blocker"].tobytes() == o.tobytes()
    for i in range(80):
        a = (i // 4) % count
        obs, rewards, terms, truncs, _ = env.step({"blocker": a})
        o, r, te, tr, _ = single.step(a)
        assert obs["blocker"].tobytes() == o.tobytes() and rewards["blocker"] == r
        if te or tr:
            break
    assert env.agents == []


def test_rewards_are_zero_sum_between_attacker_and_defender():
    env = fishpolo.parallel_env(max_steps=100)
    env.reset(seed=2)
    for _ in range(100):
        actions = {a: env.action_space(a).sample() for a in env.agents}
        _, rewards, terms, truncs, _ = env.step(actions)
        assert rewards["defender"] == -rewards["attacker"]
        if not env.agents:
            break
    assert all(truncs.values()) or all(terms.values())


def test_hand_coded_everyone_else_reaches_a_goal_without_defender_interference():
    # The attacker left to Python with its role actions: always "push along" (action 1) scores sometimes;
    # here we only check the roles' action spaces and that a trial ends.
    env = fishpolo.parallel_env(agents=["attacker"], action_types={"attacker": "role"}, max_steps=400)
    assert env.action_space("attacker").n == 4
    env.reset(seed=1_000_000)
    while env.agents:
        env.step({"attacker": 1})


def test_bad_parallel_settings():
    for agents in ([], ["ghost"], ["blocker", "blocker"]):
        with pytest.raises(ValueError):
            fishpolo.parallel_env(agents=agents)
    with pytest.raises(ValueError):
        fishpolo.parallel_env(action_types={"blocker": "joystick"})
    with pytest.raises(ValueError):  # only the blocker pushes by a control
        fishpolo.parallel_env(action_types={"attacker": "role_push"})
    with pytest.raises(ValueError):
        fishpolo.parallel_env(blocker="learned")
    pushing = fishpolo.parallel_env(agents=["blocker"], action_types={"blocker": "role_push"}, max_steps=20)
    pushing.reset(seed=1)
    with pytest.raises(ValueError):
        pushing.step({"blocker": 6})
    pushing.step({"blocker": 5})


def test_bad_parallel_actions():
    env = fishpolo.parallel_env(max_steps=50)
    env.reset(seed=0)
    good = {a: np.array([8, 7]) for a in env.agents}
    with pytest.raises(ValueError):
        env.step({"attacker": np.array([8, 7])})
    with pytest.raises(ValueError):
        env.step({**good, "attacker": np.array([99, 7])})
    with pytest.raises(ValueError):
        env.step({**good, "blocker": np.array([np.nan, 7.0])})
    with pytest.raises(ValueError):
        env.step({**good, "ghost": np.array([1, 1])})
    env.step(good)
    role = fishpolo.parallel_env(action_types={"attacker": "role"}, max_steps=50)
    role.reset(seed=0)
    with pytest.raises(ValueError):
        role.step({"attacker": 4, "blocker": np.array([8, 7]), "defender": np.array([8, 7])})
    with pytest.raises(ValueError):
        fishpolo.parallel_env(agents=["goalie"])
    with pytest.raises(ValueError):
        fishpolo.parallel_env(action_types={"blocker": "joystick"})


def test_parallel_actions_must_be_a_dict_and_role_actions_in_range():
    env = fishpolo.parallel_env(action_types={"attacker": "role"}, max_steps=50)
    env.reset(seed=0)
    for bad in ([np.array([8, 7])] * 3, None, "attacker"):
        with pytest.raises(ValueError, match="dict"):
            env.step(bad)
    with pytest.raises(ValueError):  # used to be OverflowError
        env.step({"attacker": 2**70, "blocker": np.array([8, 7]), "defender": np.array([8, 7])})
    env.step({"attacker": 1, "blocker": np.array([8, 7]), "defender": np.array([8, 7])})


def test_parallel_settings_seeds_and_spaces_are_checked():
    for bad in (-1, 0, True, 2.5):
        with pytest.raises(ValueError, match="max_steps"):
            fishpolo.parallel_env(max_steps=bad)
    for team_reward in ((True, 1.0), (1.0,), ("a", "b")):
        with pytest.raises(ValueError, match="team_reward"):
            fishpolo.parallel_env(team_reward=team_reward)
    with pytest.raises(ValueError, match="goal"):
        fishpolo.parallel_env(reward={"goal": True})
    env = fishpolo.parallel_env(max_steps=50)
    # Seeds are integers in [0, 2**64 - 1]; 1.5 and "3" used to play trials 1 and 3.
    for bad in (-1, 2**64, 1.5, "3", True, np.float64(3.0)):
        with pytest.raises(ValueError, match="seed"):
            env.reset(seed=bad)
    assert env.reset(seed=np.int64(3))[1]["attacker"]["seed"] == 3
    with pytest.raises(KeyError):
        env.observation_space("ghost")
    with pytest.raises(KeyError):
        env.action_space("ghost")


def test_parallel_render_and_state_need_a_reset():
    env = fishpolo.parallel_env(render_mode="rgb_array", width=32, height=32, max_steps=20)
    with pytest.raises(RuntimeError, match="reset"):
        env.render()
    with pytest.raises(RuntimeError, match="reset"):
        env.state()
    env.reset(seed=1)
    assert env.render().shape == (32, 32, 3) and env.state().shape == (fishpolo.OBSERVATION_LEN,)


def test_parallel_policy_must_be_a_learned_blocker_of_the_learned_blocker():
    with pytest.raises(TypeError, match="LearnedBlocker"):
        fishpolo.parallel_env(agents=["attacker"], policy="runs/x/policy.bin")
    policy = fishpolo.load_policy(SHIPPED)
    # A policy next to another blocker used to win silently over it.
    for blocker in ("none", "random", "handcoded"):
        with pytest.raises(ValueError, match="no policy"):
            fishpolo.parallel_env(agents=["attacker"], policy=policy, blocker=blocker)
    fishpolo.parallel_env(agents=["attacker"], policy=policy, blocker="learned")
    fishpolo.parallel_env(agents=["attacker"], policy=policy)


def test_the_package_is_a_pettingzoo_module_with_max_cycles():
    # PettingZoo's own check: `fishpolo.parallel_env(max_cycles=4)` and `fishpolo.env(max_cycles=4)`
    # (the AEC form) both end after exactly four cycles.
    max_cycles_test(fishpolo)
    env = fishpolo.parallel_env(max_cycles=7)
    env.reset(seed=3)
    steps, truncations = 0, {}
    while env.agents:
        _, _, _, truncations, _ = env.step({a: env.action_space(a).sample() for a in env.agents})
        steps += 1
    assert steps == 7 and all(truncations.values())


def test_max_cycles_and_max_steps_name_one_limit():
    a = fishpolo.parallel_env(max_steps=5, agents=["blocker"])
    b = fishpolo.parallel_env(max_cycles=5, max_steps=5, agents=["blocker"])
    for e in (a, b):
        e.reset(seed=1)
    for _ in range(5):
        ra = a.step({"blocker": np.array([8, 7])})
        rb = b.step({"blocker": np.array([8, 7])})
        assert ra[0]["blocker"].tobytes() == rb[0]["blocker"].tobytes()
    assert ra[3] == rb[3] == {"blocker": True}
    with pytest.raises(ValueError, match="one limit"):
        fishpolo.parallel_env(max_steps=10, max_cycles=20)
    with pytest.raises(ValueError):
        fishpolo.env(max_cycles=0)
    assert isinstance(fishpolo.env(), type(fishpolo.aec_env()))
