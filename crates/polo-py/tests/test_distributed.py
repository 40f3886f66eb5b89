"""fishpolo.distributed: a study run as Ray tasks (a local Ray of 2 CPUs) gives the same files, byte
for byte, as the same study run on local threads, and as `cargo xtask train` given the same run id;
failures are reported with their seed and the finished replicas are kept."""

import json
import os
import pathlib
import subprocess
import sys

import pytest

import fishpolo
from fishpolo import distributed

ray = pytest.importorskip("ray")

HERE = pathlib.Path(__file__).parent
WORKSPACE = HERE.parent.parent.parent
SHIPPED = WORKSPACE / "crates" / "strategies" / "policies" / "default-blocker.bin"
# Small studies: a few trials of a short game, no policy selection (its 400+ scenarios per replica
# are what makes a full replica take a minute).
SMALL = dict(trials=20, max_steps=300, selection=False, progress=False)
SEEDS = [3, 1, 2]


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield ray
    ray.shutdown()


def tree(folder):
    """Every file under `folder` (relative path -> bytes)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def local_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("local") / "study"
    distributed.train_study(SEEDS, out, backend="local", num_cpus=2, **SMALL)
    return out


def test_a_ray_study_writes_the_local_study_byte_for_byte(local_ray, local_study, tmp_path):
    out = tmp_path / "study"
    trained = distributed.train_study(SEEDS, out, backend="ray", **SMALL)
    assert trained.seeds == [1, 2, 3]
    ray_files, local_files = tree(out), tree(local_study)
    assert sorted(ray_files) == sorted(local_files)
    for name in ray_files:
        assert ray_files[name] == local_files[name], name
    # The layout of `cargo xtask train --seeds 1,2,3`: the first seed at the top, every seed in its folder.
    for seed in (1, 2, 3):
        for name in ("policy.bin", "trials.csv", "fig14.svg", "fig15.svg"):
            assert f"seed-{seed}/{name}" in ray_files
    assert ray_files["policy.bin"] == ray_files["seed-1/policy.bin"]
    assert ray_files["seed-1/policy.bin"] != ray_files["seed-2/policy.bin"]
    manifest = json.loads(ray_files["config.json"])
    assert manifest["finished"] and manifest["seeds"] == [1, 2, 3] and manifest["trials"] == 20
    assert not [n for n in ray_files if n.startswith("checkpoint")]
    # The trained policy is a real one: it loads and plays.
    assert fishpolo.load_policy(out / "seed-2" / "policy.bin").rules >= 1
    assert len((out / "seed-3" / "trials.csv").read_text().splitlines()) == 21


def xtask_binary():
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", WORKSPACE / "target"))
    for profile in ("release", "debug"):
        path = target / profile / "xtask"
        if path.is_file():
            return path
    return None


def test_the_local_study_is_what_cargo_xtask_train_writes(local_study, tmp_path):
    xtask = xtask_binary()
    if xtask is None:
        pytest.skip("no xtask binary built (cargo build -p xtask)")
    out = tmp_path / "xtask"
    run = subprocess.run(
        [str(xtask), "train", "--seeds", "3,1,2", "--trials", "20", "--max-steps", "300", "--selection", "off",
         "--threads", "2", "--out", str(out)],
        capture_output=True, text=True, cwd=WORKSPACE,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    # xtask draws a fresh run id: train the same study under that id, and every file matches.
    run_id = json.loads((out / "config.json").read_text())["run_id"]
    again = tmp_path / "again"
    distributed.train_study(SEEDS, again, backend="local", num_cpus=2, run_id=run_id, **SMALL)
    assert tree(again) == tree(out)
    # With its own id, only config.json's run id differs from the xtask folder.
    mine, theirs = tree(local_study), tree(out)
    assert sorted(mine) == sorted(theirs)
    assert [n for n in mine if mine[n] != theirs[n]] == ["config.json"]


def test_a_study_evaluation_is_the_same_under_both_backends(local_ray, local_study, tmp_path):
    by_ray = distributed.evaluate_study(local_study, range="tuning", trials=6, out=tmp_path / "ray", progress=False)
    by_threads = distributed.evaluate_study(
        local_study, range="tuning", trials=6, out=tmp_path / "local", backend="local", num_cpus=2, progress=False
    )
    assert by_ray == by_threads
    assert tree(tmp_path / "ray") == tree(tmp_path / "local")
    # Tasks of two CPUs (two threads each) give the same report.
    two = distributed.evaluate_study(
        local_study, range="tuning", trials=6, out=tmp_path / "two", threads_per_task=2, progress=False
    )
    assert two == by_ray and tree(tmp_path / "two") == tree(tmp_path / "ray")
    assert [row["seed"] for row in by_ray.rows] == [1, 2, 3]
    assert all(row["learned"]["trials"] == 6 for row in by_ray.rows)
    assert by_ray.markdown.startswith(f"Study of {local_study}: 3 replica(s), 6 evaluation trials")
    assert len(by_ray.csv.splitlines()) == 4


def test_a_failed_replica_is_reported_with_its_seed_and_the_others_are_kept(local_ray, local_study, tmp_path):
    run = tmp_path / "run"
    for name, data in tree(local_study).items():
        (run / name).parent.mkdir(parents=True, exist_ok=True)
        (run / name).write_bytes(data)
    (run / "seed-2" / "policy.bin").write_bytes(b"not a policy")
    with pytest.raises(distributed.StudyError) as caught:
        distributed.evaluate_study(run, range="tuning", trials=4, progress=False)
    error = caught.value
    assert [f.key for f in error.failures] == [2]
    assert error.failures[0].label == "seed 2" and "ValueError" in error.failures[0].error
    assert "seed 2" in str(error)
    assert sorted(error.finished) == [1, 3]
    assert all(row["learned"]["trials"] == 4 for row in error.finished.values())
    assert not (run / "study.md").exists()


def test_a_failed_training_replica_keeps_the_finished_ones(local_ray, tmp_path):
    out = tmp_path / "study"
    # Seed 2's folder is taken by a file once the folder is created: its replica cannot be written.
    real = fishpolo._core.StudyFolder

    def blocking(dir, manifest, overwrite):
        folder = real(dir, manifest, overwrite)
        (pathlib.Path(dir) / "seed-2").write_text("in the way")
        return folder

    distributed._core.StudyFolder = blocking
    try:
        with pytest.raises(distributed.StudyError) as caught:
            distributed.train_study([1, 2, 3], out, backend="ray", **SMALL)
    finally:
        distributed._core.StudyFolder = real
    assert [f.key for f in caught.value.failures] == [2]
    assert "seed-2" in caught.value.failures[0].error
    assert sorted(caught.value.finished) == [1, 3]
    assert (out / "seed-1" / "policy.bin").is_file() and (out / "seed-3" / "policy.bin").is_file()
    assert not json.loads((out / "config.json").read_text())["finished"]


def test_candidates_give_the_same_numbers_under_both_backends(local_ray, local_study):
    candidates = [SHIPPED, local_study / "seed-1" / "policy.bin", SHIPPED.read_bytes()]
    seeds = [1_000_000, 1_000_001, 1_000_007, 5]
    by_ray = distributed.evaluate_candidates(candidates, seeds, max_steps=400, progress=False)
    by_threads = distributed.evaluate_candidates(
        candidates, seeds, max_steps=400, backend="local", num_cpus=2, progress=False
    )
    assert by_ray == by_threads
    assert by_ray[0] == by_ray[2]
    assert by_ray[0].seeds == seeds
    # The numbers are the Rust evaluation's: the shipped policy on consecutive seeds.
    reference = fishpolo.evaluate("learned", 2, first_seed=1_000_000, policy=fishpolo.load_policy(SHIPPED), max_steps=400)
    assert list(reference["seeds"]) == seeds[:2]
    assert [g is not None for g in by_ray[0].goal_steps[:2]] == list(reference["goals"])
    with pytest.raises(distributed.StudyError) as caught:
        distributed.evaluate_candidates([SHIPPED, b"junk"], seeds, max_steps=400, progress=False)
    assert [f.label for f in caught.value.failures] == ["candidate 1"]
    assert caught.value.finished[0] == by_ray[0]


def test_a_probe_is_the_same_under_both_backends(local_ray):
    by_ray = distributed.probe("neighbours", range="tuning", trials=3, progress=False)
    by_threads = distributed.probe("neighbours", range="tuning", trials=3, backend="local", num_cpus=2, progress=False)
    assert by_ray == by_threads
    assert by_ray.names[0] == "interceptor" and len(by_ray.names) > 2
    assert by_ray.markdown.startswith("Interceptor Neighbours, 3 trials per blocker on the Tuning seed range")


def test_the_module_imports_ray_only_for_the_ray_backend():
    code = "import sys, fishpolo.distributed; assert 'ray' not in sys.modules, 'ray imported'"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


def test_bad_arguments_are_refused_before_any_task(tmp_path):
    with pytest.raises(ValueError):
        distributed.train_study([1, 1], tmp_path / "a", backend="local", **SMALL)
    with pytest.raises(ValueError):
        distributed.train_study([1], tmp_path / "b", backend="spark", **SMALL)
    with pytest.raises(ValueError):
        distributed.evaluate_candidates([], [1], backend="local")
    with pytest.raises(ValueError):
        distributed.probe("cousins", backend="local")
    with pytest.raises(ValueError):
        distributed.train_study([1], tmp_path / "c", backend="local", threads_per_task=0, **SMALL)
