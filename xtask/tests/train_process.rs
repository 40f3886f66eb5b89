//! `cargo xtask train` as a process: real signals to the worker and to the `cargo xtask` parent, a kill
//! between two checkpoint writes, SIGKILL, concurrent runs, stale folders and bad values. Trials are
//! short (`--max-steps 30`) so each run takes a few seconds at most.
#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

const EXE: &str = env!("CARGO_BIN_EXE_xtask");
/// Mirrors `common::RELEASE_CHILD` / `common::CHILD_EXE` and `train::TEST_STOP_*`.
const RELEASE_CHILD: &str = "FISHPOLO_XTASK_RELEASE_CHILD";
const CHILD_EXE: &str = "FISHPOLO_XTASK_CHILD_EXE";
const STOP_AFTER: &str = "FISHPOLO_TEST_STOP_AFTER_CHECKPOINTS";
const STOP_EXIT: i32 = 75;

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("train-process-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The worker itself (no release re-run).
fn worker(args: &[&str]) -> Command {
    let mut c = Command::new(EXE);
    c.args(args).env(RELEASE_CHILD, "1").env_remove(STOP_AFTER);
    c
}

/// The `cargo xtask` parent, re-running itself as its child (the built binary instead of cargo).
fn parent(args: &[&str]) -> Command {
    let mut c = Command::new(EXE);
    c.args(args)
        .env_remove(RELEASE_CHILD)
        .env(CHILD_EXE, EXE)
        .env_remove(STOP_AFTER);
    c
}

fn train_args<'a>(out: &'a str, trials: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "train",
        "--trials",
        trials,
        "--max-steps",
        "30",
        "--seeds",
        "1,2",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    args
}

fn run(command: &mut Command) -> Output {
    command.output().expect("the xtask binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn spawn(command: &mut Command) -> Child {
    command
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the xtask binary starts")
}

/// Waits until `path` exists (the run is under way), at most 60 s.
fn wait_for(path: &Path) {
    let start = Instant::now();
    while !path.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn signal(child: &Child, signal: Signal) {
    kill(Pid::from_raw(child.id() as i32), signal).unwrap();
}

fn same_file(a: &Path, b: &Path) {
    assert_eq!(
        std::fs::read(a).unwrap(),
        std::fs::read(b).unwrap(),
        "{} differs from {}",
        a.display(),
        b.display()
    );
}

fn same_outputs(a: &Path, b: &Path) {
    for file in [
        "policy.bin",
        "trials.csv",
        "seed-2/policy.bin",
        "seed-2/trials.csv",
    ] {
        same_file(&a.join(file), &b.join(file));
    }
}

#[test]
fn stop_signals_and_sigkill_to_the_worker_lose_nothing_and_resume_bit_identically() {
    let root = scratch("worker");
    let reference = root.join("reference");
    let out = run(&mut worker(&train_args(
        reference.to_str().unwrap(),
        "400",
        &[],
    )));
    assert!(out.status.success(), "{}", text(&out.stderr));

    for sig in [Signal::SIGTERM, Signal::SIGINT, Signal::SIGKILL] {
        let dir = root.join(format!("{sig:?}"));
        let child = spawn(&mut worker(&train_args(
            dir.to_str().unwrap(),
            "400",
            &["--checkpoint-every", "40"],
        )));
        wait_for(&dir.join("checkpoint-seed-1.bin"));
        wait_for(&dir.join("checkpoint-seed-2.bin"));
        signal(&child, sig);
        let output = child.wait_with_output().unwrap();
        if sig == Signal::SIGKILL {
            assert!(!output.status.success());
        } else {
            assert!(output.status.success(), "{}", text(&output.stderr));
            assert!(
                text(&output.stdout).contains("checkpoints saved"),
                "{sig:?}: {}",
                text(&output.stdout)
            );
        }
        assert!(!dir.join("policy.bin").exists(), "{sig:?}: finished anyway");
        let resumed = run(&mut worker(&["train", "--resume", dir.to_str().unwrap()]));
        assert!(
            resumed.status.success(),
            "{sig:?}: {}",
            text(&resumed.stderr)
        );
        same_outputs(&dir, &reference);
        assert!(!dir.join("checkpoint-seed-1.bin").exists());
    }
}

#[test]
fn stop_signals_to_the_parent_reach_the_worker_and_the_parent_waits() {
    let root = scratch("parent");
    for sig in [Signal::SIGINT, Signal::SIGTERM] {
        let dir = root.join(format!("{sig:?}"));
        let child = spawn(&mut parent(&train_args(
            dir.to_str().unwrap(),
            "100000",
            &["--checkpoint-every", "20"],
        )));
        wait_for(&dir.join("checkpoint-seed-2.bin"));
        signal(&child, sig);
        let output = child.wait_with_output().unwrap();
        assert!(output.status.success(), "{sig:?}: {}", text(&output.stderr));
        assert!(
            text(&output.stdout).contains("checkpoints saved"),
            "{sig:?}: the worker did not stop: {}",
            text(&output.stdout)
        );
        // The worker has exited too: the folder's lock is free, so a resume gets past it (and is
        // stopped at once by the test hook after its first checkpoint write).
        let resumed = run(worker(&["train", "--resume", dir.to_str().unwrap()])
            .env(STOP_AFTER, "1")
            .args(["--checkpoint-every", "1"]));
        assert_eq!(
            resumed.status.code(),
            Some(STOP_EXIT),
            "{sig:?}: {}",
            text(&resumed.stderr)
        );
    }
}

#[test]
fn a_kill_between_two_checkpoint_writes_makes_resume_refuse() {
    let dir = scratch("partial");
    let out = run(worker(&train_args(
        dir.to_str().unwrap(),
        "20",
        &["--threads", "1", "--checkpoint-every", "5"],
    ))
    .env(STOP_AFTER, "1"));
    assert_eq!(out.status.code(), Some(STOP_EXIT), "{}", text(&out.stderr));
    assert!(dir.join("checkpoint-seed-1.bin").exists());
    assert!(!dir.join("checkpoint-seed-2.bin").exists());
    let config_before = std::fs::read(dir.join("config.json")).unwrap();

    let resumed = run(&mut worker(&["train", "--resume", dir.to_str().unwrap()]));
    assert_eq!(resumed.status.code(), Some(1));
    let err = text(&resumed.stderr);
    assert!(err.contains("checkpoint-seed-2.bin"), "{err}");
    assert!(err.contains("cannot resume"), "{err}");
    // Nothing was rewritten or lost.
    assert_eq!(
        std::fs::read(dir.join("config.json")).unwrap(),
        config_before
    );
    assert!(dir.join("checkpoint-seed-1.bin").exists());
}

#[test]
fn a_folder_with_another_run_is_refused_unless_overwriting_and_a_busy_one_always() {
    let dir = scratch("occupied");
    let out_dir = dir.to_str().unwrap();
    let first = run(&mut worker(&train_args(out_dir, "4", &[])));
    assert!(first.status.success(), "{}", text(&first.stderr));
    let policy = std::fs::read(dir.join("policy.bin")).unwrap();

    let again = run(&mut worker(&train_args(out_dir, "6", &[])));
    assert_eq!(again.status.code(), Some(1));
    let err = text(&again.stderr);
    assert!(err.contains("holds another run's files"), "{err}");
    assert!(err.contains(out_dir), "{err}");
    assert_eq!(std::fs::read(dir.join("policy.bin")).unwrap(), policy);
    let resume = run(&mut worker(&["train", "--resume", out_dir]));
    assert!(
        text(&resume.stderr).contains("finished"),
        "{}",
        text(&resume.stderr)
    );

    // Two runs at once into one folder: the second is refused while the first holds the lock.
    let busy = spawn(&mut worker(&train_args(
        out_dir,
        "100000",
        &["--overwrite", "--checkpoint-every", "20"],
    )));
    wait_for(&dir.join("checkpoint-seed-2.bin"));
    let second = run(&mut worker(&train_args(out_dir, "6", &["--overwrite"])));
    signal(&busy, Signal::SIGTERM);
    let busy_out = busy.wait_with_output().unwrap();
    assert!(busy_out.status.success(), "{}", text(&busy_out.stderr));
    assert_eq!(second.status.code(), Some(1));
    assert!(
        text(&second.stderr).contains("in use by another training process"),
        "{}",
        text(&second.stderr)
    );
}

#[test]
fn bad_values_fail_before_anything_is_written() {
    let root = scratch("bad-values");
    let file = root.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let out = root.join("never");
    let out = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (train_args(out, "10", &["--alpha", "0.5:2"]), "alpha"),
        (
            train_args(out, "10", &["--temperature", "0.005:50"]),
            "temperature",
        ),
        (train_args(out, "10", &["--gamma", "0.3:1.5"]), "gamma"),
        (
            train_args(out, "10", &["--forward-prior", "1.7e308"]),
            "forward_prior",
        ),
        (
            vec!["train", "--trials", "10", "--threads", "0", "--out", out],
            "--threads must be at least 1",
        ),
        (
            vec!["train", "--trials", "10", "--seeds", "1,1", "--out", out],
            "seed 1 is given more than once",
        ),
        (
            vec!["train", "--trials", "10", "--out", file.to_str().unwrap()],
            "a-file",
        ),
        (
            vec![
                "eval",
                "--blockers",
                "none",
                "--first-seed",
                "18446744073709551615",
                "--trials",
                "10",
            ],
            "overflows",
        ),
    ];
    for (args, expected) in cases {
        let output = run(&mut worker(&args));
        let err = text(&output.stderr);
        assert_eq!(output.status.code().map(|c| c != 0), Some(true), "{args:?}");
        assert!(err.contains(expected), "{args:?}: {err}");
    }
    assert!(
        !root.join("never").exists(),
        "a refused run created its folder"
    );
}

#[test]
fn a_learned_options_policy_is_evaluated_and_paired_with_the_other_rows() {
    let root = scratch("learn-eval");
    let learned = root.join("learned");
    let learned_str = learned.to_str().unwrap();
    let output = run(&mut worker(&[
        "learn",
        "--learner",
        "cem-ts",
        "--budget",
        "2",
        "--max-steps",
        "30",
        "--threads",
        "1",
        "--out",
        learned_str,
    ]));
    assert!(output.status.success(), "{}", text(&output.stderr));
    assert!(text(&output.stdout).starts_with("policy made by learner cem-ts"));
    let policy = learned.join("options_policy.bin");
    let report = root.join("report");
    let eval = |policy: &Path| {
        run(&mut worker(&[
            "eval",
            "--blockers",
            "handcoded,none",
            "--options-policy",
            policy.to_str().unwrap(),
            "--trials",
            "12",
            "--max-steps",
            "30",
            "--out",
            report.to_str().unwrap(),
        ]))
    };
    let output = eval(&policy);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let markdown = std::fs::read_to_string(report.join("eval.md")).unwrap();
    // Three rows, and the options row paired with both others.
    assert_eq!(markdown.matches("| options").count(), 3, "{markdown}");
    assert!(markdown.contains("| handcoded"), "{markdown}");

    let corrupt = root.join("corrupt.bin");
    let mut bytes = std::fs::read(&policy).unwrap();
    bytes.truncate(bytes.len() / 2);
    std::fs::write(&corrupt, bytes).unwrap();
    let output = eval(&corrupt);
    assert_eq!(output.status.code().map(|c| c != 0), Some(true));
    assert!(
        text(&output.stderr).contains("corrupt.bin"),
        "{}",
        text(&output.stderr)
    );
}
