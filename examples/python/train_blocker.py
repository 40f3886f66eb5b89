"""Train a blocker with Stable-Baselines3 PPO in fishpolo's BlockerEnv and compare it, on the held-out
evaluation seeds, with the Rust game's fuzzy Q-learning blocker, its hand-coded interceptor and no blocker.

    pip install ./crates/polo-py "stable-baselines3==2.9.2"
    python examples/python/train_blocker.py --timesteps 200000 --eval-trials 300

The agent decides every ``--repeat`` control steps (0.1 s each) among the paper's five heading changes
(offsets from the bearing of the defender's blocking point, as the Rust learned blocker), and with
``--push`` also the push (``action_type="discrete_push"``: the blocker plays the attacker's strategy for
the decision, the choice the learned blocker's support mode makes by distance). Evaluation is
greedy (deterministic PPO actions) on the seeds ``first_seed .. first_seed + eval_trials``, the same seeds
``cargo xtask eval`` and ``fishpolo.evaluate`` use (from 1 000 000, never used in training: training
trials draw their seeds below that).
"""

import argparse
import json
import time

import numpy as np

import fishpolo


class TrainingSeeds(fishpolo.BlockerEnv):
    """A BlockerEnv whose unseeded resets draw training seeds below the held-out base."""

    def __init__(self, rank, **kwargs):
        super().__init__(**kwargs)
        self._seeds = np.random.default_rng(rank)

    def reset(self, *, seed=None, options=None):
        if seed is None:
            seed = int(self._seeds.integers(0, fishpolo.HELD_OUT_SEED_BASE))
        return super().reset(seed=seed, options=options)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--timesteps", type=int, default=200_000, help="PPO agent steps (decisions)")
    parser.add_argument("--repeat", type=int, default=5, help="control steps per decision (0.1 s each)")
    parser.add_argument("--push", action="store_true",
                        help="a sixth action, the push (the blocker plays the attacker's strategy for the decision)")
    parser.add_argument("--n-envs", type=int, default=8)
    parser.add_argument("--seed", type=int, default=0, help="PPO's seed")
    parser.add_argument("--eval-trials", type=int, default=500)
    parser.add_argument("--first-seed", type=int, default=fishpolo.HELD_OUT_SEED_BASE)
    parser.add_argument("--policy", help="policy.bin of `cargo xtask train`; without it one is trained here")
    parser.add_argument("--fuzzy-trials", type=int, default=2000, help="trials of the fuzzy Q blocker trained here")
    parser.add_argument("--out", default="sb3_blocker", help="where the PPO model is saved")
    args = parser.parse_args()

    try:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.env_util import make_vec_env
    except ImportError as e:
        raise SystemExit(f"this example needs Stable-Baselines3 (pip install stable-baselines3): {e}")

    # One torch thread: the policy is a small MLP, and more threads only contend with the simulation.
    torch.set_num_threads(1)
    start = time.perf_counter()
    ranks = iter(range(args.n_envs))
    action_type = "discrete_push" if args.push else "discrete"
    venv = make_vec_env(lambda: TrainingSeeds(next(ranks), action_type=action_type, action_repeat=args.repeat),
                        n_envs=args.n_envs, seed=args.seed)
    model = PPO("MlpPolicy", venv, n_steps=512, batch_size=256, gamma=0.995, gae_lambda=0.95,
                ent_coef=0.01, learning_rate=3e-4, seed=args.seed, verbose=0, device="cpu")
    model.learn(total_timesteps=args.timesteps)
    model.save(args.out)
    train_s = time.perf_counter() - start

    seeds = list(range(args.first_seed, args.first_seed + args.eval_trials))
    ppo = fishpolo.evaluate_agent(lambda obs: int(model.predict(obs, deterministic=True)[0]), args.eval_trials,
                                  first_seed=args.first_seed, name="sb3-ppo-push" if args.push else "sb3-ppo",
                                  action_type=action_type, action_repeat=args.repeat)
    rows = [ppo]
    if args.policy:
        policy = fishpolo.load_policy(args.policy)
    else:
        path = f"{args.out}_fuzzy_policy.bin"
        fishpolo.train_policy(path, trials=args.fuzzy_trials, seed=1)
        policy = fishpolo.load_policy(path)
    rows.append(fishpolo.evaluate("learned", args.eval_trials, first_seed=args.first_seed, policy=policy))
    for kind in ("handcoded", "none"):
        rows.append(fishpolo.evaluate(kind, args.eval_trials, first_seed=args.first_seed))

    print(f"PPO: {args.timesteps} decisions of {args.repeat} control steps "
          f"({args.timesteps * args.repeat} control steps) in {train_s:.0f} s")
    print(f"held-out seeds {seeds[0]}..{seeds[-1] + 1} ({len(seeds)} trials)")
    print(f"{'blocker':<13} {'win rate':>8}  {'95% Wilson':<13} {'mean steps to goal':>18}")
    for row in rows:
        lo, hi = row["ci95"]
        steps = row["mean_steps_to_goal"]
        print(f"{row['blocker']:<13} {row['win_rate']:>8.3f}  {lo:.3f}-{hi:.3f}   "
              f"{'-' if steps is None else f'{steps:.0f}':>18}")
    # Paired on the shared seeds: each pair's win-rate difference, its 95% interval and McNemar's p.
    learned, handcoded = rows[1], rows[2]
    pairs = [fishpolo.compare(ppo, learned), fishpolo.compare(ppo, handcoded), fishpolo.compare(learned, handcoded)]
    print(f"{'paired':<27} {'difference':>10}  {'95% interval':<15} {'McNemar p':>9}")
    for c in pairs:
        lo, hi = c["ci95"]
        print(f"{c['first'] + ' - ' + c['second']:<27} {c['difference']:>+10.3f}  {lo:+.3f}..{hi:+.3f}  "
              f"{c['mcnemar_p']:>9.2g}")
    plain = [{k: v for k, v in row.items() if k not in ("seeds", "goals")} for row in rows]
    with open(f"{args.out}_eval.json", "w") as f:
        json.dump({"args": vars(args), "train_seconds": train_s, "rows": plain, "paired": pairs}, f, indent=1)


if __name__ == "__main__":
    main()
