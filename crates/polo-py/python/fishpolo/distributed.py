"""Studies that outgrow one machine: training replicas, study evaluations, probes and policy-search
candidates as Ray tasks, or as threads of this process.

Every function takes ``backend="ray"`` (the default) or ``backend="local"``:

- ``"ray"``: each replica / evaluation / candidate is one Ray task (``ray.remote``) of
  ``threads_per_task`` CPUs (default 1), which its native code uses as threads. An
  already initialised Ray is used as it is; otherwise the function connects to ``address`` (or the
  ``RAY_ADDRESS`` environment variable), e.g. ``address="ray://head:10001"`` for a cluster's Ray
  client server or ``address="auto"`` on a node of a running cluster, and without either starts a
  local Ray of ``num_cpus`` CPUs (all cores when ``None``), shutting down what it started at the end
  (:func:`ray_session` holds one Ray across several calls).
  Every node needs this package installed (``pip install ./crates/polo-py``) in the same version.
- ``"local"``: the same tasks on a pool of ``num_cpus`` threads of this process (the native code
  releases the GIL), without Ray.

The tasks are the native ``fishpolo._core`` functions ``train_replica``, ``study_replica``,
``probe_candidate`` and ``evaluate_policy``: pure functions of their arguments that return file bytes
or rows instead of writing to a shared folder, so workers need no access to the driver's disk. The
driver writes every file atomically, in the layout of ``cargo xtask train`` / ``study`` / ``probe``:
a study run through Ray gives the same files, byte for byte, as the same study run locally (tested),
and as ``cargo xtask train`` given the same run id (tested when the xtask binary is built).

Progress is printed to stderr as tasks finish. A failed task is reported with its seed (or
candidate) and its error while the others go on; the finished replicas' files are kept, and the
function then raises :class:`StudyError`, which lists the failures and holds what finished.
"""

from __future__ import annotations

import functools
import json
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ThreadPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from . import _core

__all__ = [
    "Backend",
    "TaskFailure",
    "StudyError",
    "TrainedStudy",
    "StudyReport",
    "ProbeReport",
    "CandidateResult",
    "train_study",
    "evaluate_study",
    "probe",
    "evaluate_candidates",
    "ray_session",
]

Backend = Literal["ray", "local"]
"""Where the tasks run: Ray tasks (``"ray"``) or threads of this process (``"local"``)."""

StrPath = str | os.PathLike[str]


@dataclass(frozen=True)
class TaskFailure:
    """One task that failed: what it was for (a seed, a candidate index) and its error."""

    key: int
    label: str
    error: str


class StudyError(RuntimeError):
    """Some tasks of a study failed; ``failures`` says which and why, ``finished`` holds the results
    of the tasks that did finish (for a training study: the seeds whose files were written)."""

    def __init__(self, what: str, failures: list[TaskFailure], finished: dict[int, Any]) -> None:
        lines = "\n".join(f"  {f.label}: {f.error}" for f in failures)
        super().__init__(f"{what}: {len(failures)} of {len(failures) + len(finished)} task(s) failed\n{lines}")
        self.failures = failures
        self.finished = finished


@dataclass(frozen=True)
class TrainedStudy:
    """A finished training study: its run folder and manifest (``config.json``)."""

    out: Path
    seeds: list[int]
    manifest: str


@dataclass(frozen=True)
class StudyReport:
    """A study's tables, as ``cargo xtask study`` prints and writes them."""

    text: str
    markdown: str
    csv: str
    rows: list[dict[str, Any]] = field(default_factory=list)


@dataclass(frozen=True)
class ProbeReport:
    """A probe's tables, as ``cargo xtask probe`` prints them (``markdown`` is its ``--out`` file)."""

    names: list[str]
    text: str
    markdown: str


@dataclass(frozen=True)
class CandidateResult:
    """One candidate policy on the scenario seeds: per seed the control step of the goal (``None``
    when defended) and the blocker's summed reward terms."""

    seeds: list[int]
    goal_steps: list[int | None]
    rewards: list[float]

    @property
    def trials(self) -> int:
        """Scenarios played."""
        return len(self.seeds)

    @property
    def wins(self) -> int:
        """Scenarios the offence won (a goal)."""
        return sum(step is not None for step in self.goal_steps)

    @property
    def win_rate(self) -> float:
        """The offence's win rate (lower is a better blocker)."""
        return self.wins / self.trials


# The task bodies: module-level functions, so Ray pickles them by reference and a worker imports
# this module.


def _train_replica(manifest: str, seed: int, threads: int) -> list[tuple[str, bytes]]:
    return _core.train_replica(manifest, seed, threads)


def _study_replica(
    manifest: str, seed: int, policy: bytes, trials_csv: str, range_: str, trials: int, threads: int
) -> str:
    return _core.study_replica(manifest, seed, policy, trials_csv, range_, trials, threads)


def _study_report(
    run: str, manifest: str, rows: list[str], policies: list[bytes], range_: str, trials: int, threads: int
) -> tuple[str, str, str]:
    return _core.study_report(run, manifest, rows, policies, range_, trials, threads)


def _probe_candidate(family: str, index: int, range_: str, trials: int, threads: int) -> str:
    return _core.probe_candidate(family, index, range_, trials, threads)


def _evaluate_policy(
    policy: bytes, seeds: list[int], max_steps: int, threads: int
) -> list[tuple[int, int | None, float]]:
    return _core.evaluate_policy(policy, seeds, max_steps, threads)


@dataclass(frozen=True)
class _Task:
    key: int
    label: str
    args: tuple[Any, ...]


def _error_text(error: BaseException) -> str:
    # A Ray task error wraps the worker's exception: report that one, not Ray's traceback.
    cause = getattr(error, "cause", None)
    inner = cause if isinstance(cause, BaseException) else error
    return f"{type(inner).__name__}: {inner}"


class _Progress:
    def __init__(self, what: str, total: int, show: bool) -> None:
        self.what, self.total, self.show = what, total, show
        self.done = 0
        self.started = time.monotonic()

    def report(self, task: _Task, failure: str | None) -> None:
        self.done += 1
        if not self.show:
            return
        elapsed = time.monotonic() - self.started
        status = "done" if failure is None else f"FAILED: {failure}"
        print(f"{self.what} [{self.done}/{self.total}] {task.label} {status} ({elapsed:.1f} s)", file=sys.stderr, flush=True)


@contextmanager
def ray_session(address: str | None = None, num_cpus: int | None = None) -> Iterator[Any]:
    """Ray for the tasks: the initialised one as it is, else a connection to ``address`` (or
    ``RAY_ADDRESS``), else a local Ray of ``num_cpus`` CPUs (dashboard off); what it started is shut
    down on exit. Hold one around several calls to keep one Ray (and its warm workers) for all."""
    try:
        import ray
    except ImportError as error:  # pragma: no cover - the test set-up installs ray
        raise ImportError("backend='ray' needs Ray: pip install 'ray==2.61.0'") from error
    if ray.is_initialized():
        yield ray
        return
    address = address or os.environ.get("RAY_ADDRESS")
    if address:
        ray.init(address=address)
    else:
        ray.init(num_cpus=num_cpus, include_dashboard=False, log_to_driver=False, configure_logging=False)
    try:
        yield ray
    finally:
        ray.shutdown()


def _run(
    what: str,
    body: Callable[..., Any],
    tasks: list[_Task],
    on_done: Callable[[_Task, Any], None],
    *,
    backend: Backend,
    address: str | None,
    num_cpus: int | None,
    progress: bool,
    cpus_per_task: int = 1,
) -> list[TaskFailure]:
    """Runs `body(*task.args)` for every task (each a Ray task of `cpus_per_task` CPUs, or a thread),
    calls `on_done` in this process as each finishes, and returns the failures (of the task or of its
    `on_done`) in task order."""
    meter = _Progress(what, len(tasks), progress)
    failures: list[TaskFailure] = []

    def finish(task: _Task, get: Callable[[], Any]) -> None:
        try:
            on_done(task, get())
        except Exception as error:  # noqa: BLE001 - every failure is reported with its task
            failures.append(TaskFailure(task.key, task.label, _error_text(error)))
            meter.report(task, failures[-1].error)
        else:
            meter.report(task, None)

    if backend == "local":
        workers = num_cpus if num_cpus is not None else (os.cpu_count() or 1)
        if workers < 1:
            raise ValueError(f"num_cpus must be at least 1, got {workers}")
        with ThreadPoolExecutor(max_workers=workers) as pool:
            futures: dict[Future[Any], _Task] = {pool.submit(body, *t.args): t for t in tasks}
            for future in as_completed(futures):
                finish(futures[future], future.result)
    elif backend == "ray":
        with ray_session(address, num_cpus) as ray:
            remote = ray.remote(num_cpus=cpus_per_task, max_retries=0)(body)
            pending = {remote.remote(*t.args): t for t in tasks}
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                for ref in ready:
                    finish(pending.pop(ref), functools.partial(ray.get, ref))
    else:
        raise ValueError(f"backend must be 'ray' or 'local', got {backend!r}")
    failures.sort(key=lambda f: f.key)
    return failures


def _check_threads(threads_per_task: int, backend: Backend) -> None:
    if backend not in ("ray", "local"):
        raise ValueError(f"backend must be 'ray' or 'local', got {backend!r}")
    if threads_per_task < 1:
        raise ValueError(f"threads_per_task must be at least 1, got {threads_per_task}")


def train_study(
    seeds: Sequence[int],
    out: StrPath,
    *,
    trials: int = 1000,
    max_steps: int = 3000,
    preset: str = "default",
    variant: str = "paper",
    selection: bool | None = None,
    config: str | None = None,
    run_id: str | None = None,
    overwrite: bool = False,
    backend: Backend = "ray",
    address: str | None = None,
    num_cpus: int | None = None,
    threads_per_task: int = 1,
    progress: bool = True,
) -> TrainedStudy:
    """Trains one blocker replica per seed into the run folder ``out``, as
    ``cargo xtask train --seeds ... --preset P --variant V --trials T --max-steps M --out DIR`` does
    (``selection=True/False``: ``--selection on/off``; ``None`` keeps the preset's). ``config``, the
    JSON of a training configuration (a run's ``config.json``), replaces those five settings.

    The run id in ``config.json`` is ``run_id`` when given, else a digest of the study's manifest:
    the same study gets the same files wherever and however it runs. Raises :class:`StudyError`
    when a replica failed, after writing the others' files (``config.json`` then stays unfinished).
    """
    _check_threads(threads_per_task, backend)
    manifest = _core.study_manifest(
        list(seeds), trials, max_steps, preset, variant, selection, config, run_id
    )
    ordered = sorted(seeds)
    folder = _core.StudyFolder(out, manifest, overwrite)
    tasks = [_Task(s, f"seed {s}", (manifest, s, threads_per_task)) for s in ordered]

    def write(task: _Task, files: list[tuple[str, bytes]]) -> None:
        folder.write_replica(task.key, files)

    failures = _run(
        "train", _train_replica, tasks, write,
        backend=backend, address=address, num_cpus=num_cpus, progress=progress, cpus_per_task=threads_per_task,
    )
    if failures:
        raise StudyError(f"training study in {out}", failures, {s: True for s in folder.written})
    folder.finish()
    return TrainedStudy(Path(out), ordered, manifest)


def _read_manifest(run: Path) -> str:
    manifest = (run / "config.json").read_text()
    if not json.loads(manifest).get("finished", False):
        raise ValueError(f"{run} is not a finished run (resume it first): nothing to study")
    return manifest


def evaluate_study(
    run: StrPath,
    *,
    range: str = "reporting",
    trials: int = 1000,
    out: StrPath | None = None,
    backend: Backend = "ray",
    address: str | None = None,
    num_cpus: int | None = None,
    threads_per_task: int = 1,
    progress: bool = True,
) -> StudyReport:
    """Evaluates every replica of the finished run ``run`` on the first ``trials`` seeds of
    ``range`` (tuning, reporting, confirmation or holdout), one task per replica, and writes
    ``study.md`` and ``study.csv`` into ``out`` (default: the run folder), as
    ``cargo xtask study RUN --range R --trials N`` does with the same ``RUN`` string.

    Each task also plays the interceptor, and the report task once more (the local command plays it
    once): tasks that share nothing cost one evaluation in four more. Raises :class:`StudyError`
    when a replica failed (its ``finished`` maps the other seeds to their rows).
    """
    _check_threads(threads_per_task, backend)
    run_dir = Path(run)
    manifest = _read_manifest(run_dir)
    seeds: list[int] = json.loads(manifest)["seeds"]
    policies: dict[int, bytes] = {}
    tasks = []
    for seed in seeds:
        folder = _core.replica_dir(run_dir, manifest, seed)
        policies[seed] = (folder / "policy.bin").read_bytes()
        curve = (folder / "trials.csv").read_text()
        tasks.append(_Task(seed, f"seed {seed}", (manifest, seed, policies[seed], curve, range, trials, threads_per_task)))
    rows: dict[int, str] = {}

    def keep(task: _Task, row: str) -> None:
        rows[task.key] = row

    options: dict[str, Any] = dict(
        backend=backend, address=address, num_cpus=num_cpus, progress=progress, cpus_per_task=threads_per_task
    )
    failures = _run("study", _study_replica, tasks, keep, **options)
    if failures:
        raise StudyError(f"study of {run}", failures, {s: json.loads(r) for s, r in rows.items()})
    reports: list[tuple[str, str, str]] = []
    report_task = _Task(
        0, "report",
        (str(run), manifest, [rows[s] for s in seeds], [policies[s] for s in seeds], range, trials, threads_per_task),
    )
    failures = _run("study", _study_report, [report_task], lambda _, r: reports.append(r), **options)
    if failures:
        raise StudyError(f"study report of {run}", failures, {s: json.loads(r) for s, r in rows.items()})
    text, markdown, csv = reports[0]
    target = Path(out) if out is not None else run_dir
    target.mkdir(parents=True, exist_ok=True)
    _core.write_atomic(target / "study.md", markdown.encode())
    _core.write_atomic(target / "study.csv", csv.encode())
    return StudyReport(text, markdown, csv, [json.loads(rows[s]) for s in seeds])


def probe(
    family: str = "neighbours",
    *,
    range: str = "tuning",
    trials: int = 1000,
    out: StrPath | None = None,
    backend: Backend = "ray",
    address: str | None = None,
    num_cpus: int | None = None,
    threads_per_task: int = 1,
    progress: bool = True,
) -> ProbeReport:
    """Plays every blocker of the interceptor's ``family`` (``"neighbours"`` or ``"combinations"``)
    on the first ``trials`` seeds of ``range``, one task per blocker, and pairs each with the
    interceptor, as ``cargo xtask probe --family F --range R --trials N [--out FILE]`` does (the
    Markdown is written to ``out`` when given). Raises :class:`StudyError` when a blocker failed."""
    _check_threads(threads_per_task, backend)
    names = _core.probe_family(family)
    tasks = [_Task(i, name, (family, i, range, trials, threads_per_task)) for i, name in enumerate(names)]
    results: dict[int, str] = {}

    def keep(task: _Task, result: str) -> None:
        results[task.key] = result

    failures = _run(
        "probe", _probe_candidate, tasks, keep,
        backend=backend, address=address, num_cpus=num_cpus, progress=progress, cpus_per_task=threads_per_task,
    )
    if failures:
        raise StudyError(f"probe of the {family} family", failures, {k: json.loads(v) for k, v in results.items()})
    text, markdown = _core.probe_report(family, [results[i] for i in sorted(results)], range, trials)
    if out is not None:
        _core.write_atomic(Path(out), markdown.encode())
    return ProbeReport(names, text, markdown)


def _policy_bytes(policy: StrPath | bytes) -> bytes:
    if isinstance(policy, bytes):
        return policy
    return Path(policy).read_bytes()


def evaluate_candidates(
    policies: Sequence[StrPath | bytes],
    seeds: Sequence[int],
    *,
    max_steps: int = 3000,
    backend: Backend = "ray",
    address: str | None = None,
    num_cpus: int | None = None,
    threads_per_task: int = 1,
    progress: bool = True,
) -> list[CandidateResult]:
    """Plays each candidate policy (a ``policy.bin`` path or its bytes) greedily on every scenario
    seed of ``seeds``, one task per candidate: one generation of a policy search. Results are in the
    order of ``policies``, per seed in the order of ``seeds``. Raises :class:`StudyError` when a
    candidate failed (a corrupt policy, say), with the others' results in ``finished``."""
    _check_threads(threads_per_task, backend)
    images = [_policy_bytes(p) for p in policies]
    if not images:
        raise ValueError("policies must hold at least one candidate")
    seed_list = [int(s) for s in seeds]
    tasks = [
        _Task(i, f"candidate {i}", (image, seed_list, max_steps, threads_per_task)) for i, image in enumerate(images)
    ]
    results: dict[int, CandidateResult] = {}

    def keep(task: _Task, played: list[tuple[int, int | None, float]]) -> None:
        results[task.key] = CandidateResult([s for s, _, _ in played], [g for _, g, _ in played], [r for _, _, r in played])

    failures = _run(
        "candidates", _evaluate_policy, tasks, keep,
        backend=backend, address=address, num_cpus=num_cpus, progress=progress, cpus_per_task=threads_per_task,
    )
    if failures:
        raise StudyError("candidate evaluation", failures, dict(results))
    return [results[i] for i in sorted(results)]
