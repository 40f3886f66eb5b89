//! Options and paths shared by the tasks.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};

use clap::ValueEnum;
use polo_sim::WorldConfig;
use strategies::game::GameConfig;

/// Errors of the tasks: the library's typed errors, shown with their message.
pub type TaskResult<T = ()> = Result<T, Box<dyn std::error::Error>>;

/// Folder holding the training runs, relative to the workspace root.
pub const RUNS_DIR: &str = "runs";
/// Name of the link (or folder) pointing at the most recent training run inside [`RUNS_DIR`].
pub const LATEST: &str = "latest";
/// File name of the learned policy in a run folder.
pub use polo_lab::run_folder::POLICY_FILE;

/// Water disturbances of the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Noise {
    /// No currents, no vision noise.
    Calm,
    /// The simulator's default currents and vision noise.
    Default,
}

impl Noise {
    /// The world configuration for this noise setting.
    pub fn world(self) -> WorldConfig {
        match self {
            Noise::Calm => WorldConfig::calm(),
            Noise::Default => WorldConfig::default(),
        }
    }
}

/// A game with this noise and step limit (at most the paper's 3000), the rest at its defaults.
pub fn game_config(noise: Noise, max_steps: u32) -> TaskResult<GameConfig> {
    if max_steps == 0 || max_steps > strategies::game::DEFAULT_MAX_STEPS {
        return Err(format!(
            "--max-steps must be in 1..={} (the paper's trial length), got {max_steps}",
            strategies::game::DEFAULT_MAX_STEPS
        )
        .into());
    }
    Ok(GameConfig {
        world: noise.world(),
        max_steps,
        ..GameConfig::default()
    })
}

/// Worker threads: the requested count (at least 1), or every core.
pub fn thread_count(requested: Option<usize>) -> TaskResult<usize> {
    match requested {
        Some(0) => Err("--threads must be at least 1".into()),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// The options every playing task shares (`eval`, `learn`, `curves`): the game and the threads.
#[derive(Debug, Clone, clap::Args)]
pub struct PlayArgs {
    /// Control steps per trial before it counts as defended (at most 3000).
    #[arg(long, default_value_t = 3000)]
    pub max_steps: u32,
    /// Water disturbances.
    #[arg(long, value_enum, default_value_t = Noise::Default)]
    pub noise: Noise,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
}

impl PlayArgs {
    /// The game these options describe, checked ([`game_config`]).
    pub fn game(&self) -> TaskResult<GameConfig> {
        game_config(self.noise, self.max_steps)
    }

    /// The worker threads, checked ([`thread_count`]).
    pub fn threads(&self) -> TaskResult<usize> {
        thread_count(self.threads)
    }
}

/// The workspace root (xtask runs from anywhere inside it through `cargo xtask`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// The default policy: `runs/latest/policy.bin` under the workspace root.
pub fn default_policy_path() -> PathBuf {
    workspace_root()
        .join(RUNS_DIR)
        .join(LATEST)
        .join(POLICY_FILE)
}

/// Set in the environment of the release child so it never re-executes itself again.
pub const RELEASE_CHILD: &str = "FISHPOLO_XTASK_RELEASE_CHILD";
/// Test-only: the executable to run as the release child instead of `cargo run --release` (the
/// process tests point it at the built binary to check signal forwarding without a release build).
pub const CHILD_EXE: &str = "FISHPOLO_XTASK_CHILD_EXE";

/// Process id of the release child once started (0 before), for the signal forwarder.
static CHILD_PID: AtomicU32 = AtomicU32::new(0);
/// A stop signal arrived before the child was started: forward it as soon as it is.
static STOP_PENDING: AtomicBool = AtomicBool::new(false);

/// `cargo xtask` builds in the dev profile, where the simulation is many times slower: training and
/// evaluation re-run themselves as `cargo run --release -p xtask -- <same arguments>` and exit with its
/// status. A stop signal (SIGINT, SIGTERM, SIGHUP) sent to this process is forwarded to the child as
/// SIGINT (a terminal's Ctrl-C reaches both), and this process waits for the child to save its
/// checkpoints and exit.
pub fn rerun_in_release_if_debug() {
    if !cfg!(debug_assertions) || std::env::var_os(RELEASE_CHILD).is_some() {
        return;
    }
    if let Err(err) = ctrlc::set_handler(|| {
        STOP_PENDING.store(true, Ordering::SeqCst);
        forward_stop(CHILD_PID.load(Ordering::SeqCst));
    }) {
        eprintln!("warning: stop signals will not reach the release build ({err})");
    }
    let mut command = match std::env::var_os(CHILD_EXE) {
        Some(exe) => std::process::Command::new(exe),
        None => {
            eprintln!("(re-running in the release profile for simulation speed)");
            let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
            let mut c = std::process::Command::new(cargo);
            c.args(["run", "--release", "--quiet", "--package", "xtask", "--"]);
            c
        }
    };
    command
        .args(std::env::args_os().skip(1))
        .env(RELEASE_CHILD, "1");
    let mut child = match command.spawn() {
        Ok(child) => child,
        Err(err) => {
            eprintln!(
                "error: cannot run the release build ({err}); continuing in this debug build"
            );
            return;
        }
    };
    CHILD_PID.store(child.id(), Ordering::SeqCst);
    if STOP_PENDING.load(Ordering::SeqCst) {
        forward_stop(child.id());
    }
    match child.wait() {
        Ok(status) => std::process::exit(exit_code(status)),
        Err(err) => {
            eprintln!("error: lost the release build ({err})");
            std::process::exit(1);
        }
    }
}

/// The exit code mirroring a child's status (128 + signal when it was killed by one).
fn exit_code(status: std::process::ExitStatus) -> i32 {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            return 128 + signal;
        }
    }
    status.code().unwrap_or(1)
}

/// Sends SIGINT to the child `pid` (0: not started yet; the pending flag covers it).
#[cfg(unix)]
fn forward_stop(pid: u32) {
    use nix::sys::signal::{Signal, kill};
    use nix::unistd::Pid;
    if let Ok(raw) = i32::try_from(pid)
        && raw > 0
    {
        // The child may have exited already: nothing to stop then.
        let _ = kill(Pid::from_raw(raw), Signal::SIGINT);
    }
}

/// Without Unix signals the console's Ctrl-C reaches the child directly.
#[cfg(not(unix))]
fn forward_stop(_pid: u32) {}

/// Set by a stop signal once [`interrupted`] has installed the handler.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The stop flag: the first call installs the handler of SIGINT, SIGTERM and SIGHUP (Ctrl-C and
/// Ctrl-Break elsewhere); the flag turns true on any of them, and long tasks check it between trials.
pub fn interrupted() -> &'static AtomicBool {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    INSTALLED.get_or_init(|| {
        let handler = || {
            if !INTERRUPTED.swap(true, Ordering::SeqCst) {
                eprintln!("\nstopping after the trials in progress; saving checkpoints");
            }
        };
        if let Err(err) = ctrlc::set_handler(handler) {
            eprintln!("warning: a stop signal will not save a checkpoint ({err})");
        }
    });
    &INTERRUPTED
}
