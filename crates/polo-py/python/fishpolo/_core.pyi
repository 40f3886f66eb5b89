"""Types of the native module ``fishpolo._core`` (the Rust game, built by maturin from ``src/``).

The public API is the pure-Python modules of :mod:`fishpolo`; this stub types the layer under them.
``tests/test_typing.py`` checks it against the built module with ``mypy.stubtest``.
"""

import os
import pathlib
from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "VERSION",
    "OBSERVATION_LEN",
    "OBSERVATION_NAMES",
    "MAX_VECTOR_WORLDS",
    "MAX_FRAME_SIDE",
    "PRIMITIVE_ACTIONS",
    "BLOCKER_ACTIONS",
    "HEADING_CHANGE_RANGE",
    "HEADING_CHANGES",
    "HELD_OUT_SEED_BASE",
    "MAX_TRIALS",
    "observation_bounds",
    "run_trial",
    "evaluate",
    "compare",
    "wilson_interval",
    "load_policy",
    "train_policy",
    "Core",
    "VectorCore",
    "LearnedPolicy",
    "REPLICA_FILES",
    "study_manifest",
    "train_replica",
    "study_replica",
    "study_report",
    "probe_family",
    "probe_candidate",
    "probe_report",
    "evaluate_policy",
    "replica_dir",
    "write_atomic",
    "StudyFolder",
]

_Float64Array = npt.NDArray[np.float64]
_BoolArray = npt.NDArray[np.bool_]
_Uint8Array = npt.NDArray[np.uint8]

VERSION: str
OBSERVATION_LEN: int
OBSERVATION_NAMES: list[str]
MAX_VECTOR_WORLDS: int
MAX_FRAME_SIDE: int
PRIMITIVE_ACTIONS: int
BLOCKER_ACTIONS: int
HEADING_CHANGE_RANGE: tuple[float, float]
HEADING_CHANGES: list[float]
HELD_OUT_SEED_BASE: int
MAX_TRIALS: int
REPLICA_FILES: list[str]

def observation_bounds() -> tuple[_Float64Array, _Float64Array]: ...
def run_trial(
    seed: int,
    blocker: str = "handcoded",
    policy: LearnedPolicy | None = None,
    actions: list[int] | None = None,
    changes: list[float] | None = None,
    max_steps: int = 3000,
    noise: bool = True,
    defender: bool = True,
    reward: dict[str, float] | None = None,
    heading_reference: str = "blocking_point",
    substep: float = 0.01,
) -> dict[str, Any]: ...
def evaluate(
    blocker: str,
    trials: int,
    first_seed: int = ...,
    policy: LearnedPolicy | None = None,
    max_steps: int = 3000,
    noise: bool = True,
    threads: int = 0,
    substep: float = 0.01,
) -> dict[str, Any]: ...
def compare(
    first: list[bool],
    second: list[bool],
    first_name: str = "first",
    second_name: str = "second",
) -> dict[str, Any]: ...
def wilson_interval(wins: int, trials: int) -> tuple[float, float]: ...
def load_policy(path: str | os.PathLike[str]) -> LearnedPolicy: ...
def train_policy(
    path: str | os.PathLike[str],
    trials: int,
    seed: int = 1,
    max_steps: int = 3000,
    variant: str = "paper",
) -> int: ...
def study_manifest(
    seeds: list[int],
    trials: int = 1000,
    max_steps: int = 3000,
    preset: str = "default",
    variant: str = "paper",
    selection: bool | None = None,
    config: str | None = None,
    run_id: str | None = None,
) -> str: ...
def train_replica(manifest: str, seed: int, threads: int = 1) -> list[tuple[str, bytes]]: ...
def study_replica(
    manifest: str,
    seed: int,
    policy: bytes,
    trials_csv: str,
    range: str = "reporting",
    trials: int = 1000,
    threads: int = 1,
) -> str: ...
def study_report(
    run: str,
    manifest: str,
    rows: list[str],
    policies: list[bytes],
    range: str = "reporting",
    trials: int = 1000,
    threads: int = 1,
) -> tuple[str, str, str]: ...
def probe_family(family: str) -> list[str]: ...
def probe_candidate(family: str, index: int, range: str = "tuning", trials: int = 1000, threads: int = 1) -> str: ...
def probe_report(family: str, results: list[str], range: str = "tuning", trials: int = 1000) -> tuple[str, str]: ...
def evaluate_policy(
    policy: bytes, seeds: list[int], max_steps: int = 3000, threads: int = 1
) -> list[tuple[int, int | None, float]]: ...
def replica_dir(run: str | os.PathLike[str], manifest: str, seed: int) -> pathlib.Path: ...
def write_atomic(path: str | os.PathLike[str], bytes: bytes) -> None: ...
@final
class StudyFolder:
    """A study's run folder held (locked) by the driver while replicas' files arrive."""

    def __new__(cls, dir: str | os.PathLike[str], manifest: str, overwrite: bool = False) -> StudyFolder: ...
    def write_replica(self, seed: int, files: list[tuple[str, bytes]]) -> None: ...
    def finish(self) -> None: ...
    @property
    def written(self) -> list[int]: ...
    @property
    def dir(self) -> pathlib.Path: ...

@final
class Core:
    """One game stepped from Python (the blocker's or every fish's controls)."""

    def __new__(
        cls,
        max_steps: int = 3000,
        noise: bool = True,
        defender: bool = True,
        reward: dict[str, float] | None = None,
        team_reward: tuple[float, float] | None = None,
        blocker: str = "handcoded",
        policy: LearnedPolicy | None = None,
        repeat: int = 1,
        heading_reference: str = "blocking_point",
        substep: float = 0.01,
    ) -> Core: ...
    def __copy__(self) -> Core: ...
    def __deepcopy__(self, _memo: Any) -> Core: ...
    def reset(self, seed: int, record: bool = False) -> _Float64Array: ...
    def step_blocker(
        self, kind: int, a: int, b: int, value: float
    ) -> tuple[_Float64Array, float, bool, bool]: ...
    def step_all(
        self, controls: tuple[tuple[int, int, int, float], ...] | list[tuple[int, int, int, float]]
    ) -> tuple[_Float64Array, tuple[float, float, float], bool, bool]: ...
    def observe(self, fish: int) -> _Float64Array: ...
    def observe_all(self) -> _Float64Array: ...
    def observed_poses(self) -> _Float64Array: ...
    @property
    def steps(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def done(self) -> bool: ...
    @property
    def max_steps(self) -> int: ...
    @property
    def substep(self) -> float: ...
    @property
    def repeat(self) -> int: ...
    def render_rgb(self, width: int, height: int) -> _Uint8Array: ...
    def render_html(self) -> str: ...

@final
class VectorCore:
    """N blocker games stepped in one call, over threads, with the GIL released."""

    def __new__(
        cls,
        num_envs: int,
        action_type: str = "discrete",
        max_steps: int = 3000,
        noise: bool = True,
        defender: bool = True,
        threads: int = 0,
        heading_reference: str = "blocking_point",
        substep: float = 0.01,
        autoreset: str = "same_step",
    ) -> VectorCore: ...
    def __copy__(self) -> VectorCore: ...
    def __deepcopy__(self, _memo: Any) -> VectorCore: ...
    def reset(self, seed: int) -> _Float64Array: ...
    def reset_worlds(self, mask: _BoolArray, seeds: list[int | None] | None = None) -> _Float64Array: ...
    def step(
        self, actions: npt.ArrayLike
    ) -> tuple[_Float64Array, _Float64Array, _BoolArray, _BoolArray, _Float64Array]: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def threads(self) -> int: ...
    def seeds(self) -> list[int]: ...

@final
class LearnedPolicy:
    """A learned fuzzy blocker read from a policy file."""

    def act(self, env: Core) -> tuple[int, int]: ...
    def __copy__(self) -> LearnedPolicy: ...
    def __deepcopy__(self, _memo: Any) -> LearnedPolicy: ...
    def reset(self) -> None: ...
    @property
    def rules(self) -> int: ...
    @property
    def hold_steps(self) -> int: ...
    @property
    def push_beyond(self) -> float | None: ...
    @property
    def block_lateral(self) -> float: ...
    @property
    def path(self) -> pathlib.Path: ...
