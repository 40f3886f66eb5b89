"""The learned fuzzy blocker and the Rust game's own trials and evaluation."""

import numpy as np

from . import _core


class LearnedBlocker:
    """The learned fuzzy blocker of a policy file (``cargo xtask train`` writes ``runs/<name>/policy.bin``).

    ``act(env)`` returns the gait command ``[speed_level, turn_level]`` (int64) the Rust game's learned
    blocker (its Mamdani controller, decisions held ``hold_steps`` control steps) gives in ``env``'s
    current state; step a ``BlockerEnv(action_type="command")`` with it. Played from ``reset(seed=s)``
    to the end, this is the Rust game's learned trial of seed ``s``, bit for bit.
    """

    def __init__(self, native):
        self._native = native

    def act(self, env):
        env = getattr(env, "unwrapped", env)
        if getattr(env, "action_type", None) != "command":
            raise ValueError("the learned blocker acts through fish commands: use BlockerEnv(action_type='command')")
        speed, turn = self._native.act(env.core)
        return np.array([speed, turn], dtype=np.int64)

    @property
    def rules(self):
        """Joint states with a rule."""
        return self._native.rules

    @property
    def hold_steps(self):
        """Control steps each decision is held."""
        return self._native.hold_steps

    @property
    def push_beyond(self):
        """Defender-to-disk distance (m) beyond which the blocker pushes the disk, or ``None`` if it never does."""
        return self._native.push_beyond

    @property
    def block_lateral(self):
        """Shift (m) of the blocking point toward the disk's side of the defender's heading line (0: the interceptor's point)."""
        return self._native.block_lateral

    def __repr__(self):
        return repr(self._native)


def load_policy(path):
    """Reads a policy file written by ``cargo xtask train``; ``OSError`` if missing, ``ValueError`` if corrupt."""
    return LearnedBlocker(_core.load_policy(str(path)))


def train_policy(path, trials, seed=1, max_steps=3000, variant="paper"):
    """Trains the fuzzy Q-learning blocker in Rust (one replica of ``cargo xtask train``) and writes its policy to ``path``; returns its rule count."""
    return _core.train_policy(str(path), int(trials), seed=int(seed), max_steps=int(max_steps), variant=variant)


def run_trial(seed, blocker="handcoded", policy=None, actions=None, changes=None, max_steps=3000, noise=True,
              defender=True, reward=None, heading_reference="blocking_point"):
    """One trial of the Rust game (``strategies::run_trial``): a dict with ``steps``, ``goal``, ``rewards``,
    ``total_reward`` and, for a blocker scripted by ``actions`` (indices 0..5) or ``changes`` (rad), the
    ``observed`` world-frame poses (steps, 3, 3) the blocker saw."""
    native = policy._native if policy is not None else None
    return _core.run_trial(int(seed), blocker=blocker, policy=native,
                           actions=None if actions is None else [int(a) for a in actions],
                           changes=None if changes is None else [float(c) for c in changes],
                           max_steps=max_steps, noise=noise, defender=defender, reward=reward,
                           heading_reference=heading_reference)


def evaluate(blocker, trials, first_seed=_core.HELD_OUT_SEED_BASE, policy=None, max_steps=3000, noise=True, threads=0):
    """The offence's win rate with a Rust blocker (``none``, ``random``, ``handcoded``, ``learned`` with
    ``policy``) on ``trials`` seeds from ``first_seed`` (the held-out evaluation seeds by default)."""
    native = policy._native if policy is not None else None
    return _core.evaluate(blocker, int(trials), first_seed=int(first_seed), policy=native,
                          max_steps=max_steps, noise=noise, threads=threads)
