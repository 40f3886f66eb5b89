//! `cargo xtask export-fll`: the learned blocker's Mamdani controller as FuzzyLite Language text.

use std::path::{Path, PathBuf};

use clap::Args;
use polo_report::{policy_fll, write_atomic};
use strategies::blocker::Policy;

use crate::common::{TaskResult, default_policy_path};

/// Options of `cargo xtask export-fll`.
#[derive(Debug, Args)]
pub struct ExportFllArgs {
    /// Policy file of the learned blocker [default: runs/latest/policy.bin].
    #[arg(long)]
    pub policy: Option<PathBuf>,
    /// FLL file to write [default: blocker.fll beside the policy].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the task.
pub fn run(args: &ExportFllArgs) -> TaskResult {
    let policy_path = args.policy.clone().unwrap_or_else(default_policy_path);
    if args.policy.is_none() && !policy_path.exists() {
        return Err(format!(
            "no trained run: {} does not exist; run `cargo xtask train` first, or export the shipped \
             policy with --policy crates/strategies/policies/default-blocker.bin --out blocker.fll",
            policy_path.display()
        )
        .into());
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| policy_path.with_file_name("blocker.fll"));
    export(&policy_path, &out)
}

/// Loads the policy at `policy_path` and writes its controller to `out` as FLL.
pub fn export(policy_path: &Path, out: &Path) -> TaskResult {
    let policy = Policy::load(policy_path)
        .map_err(|e| format!("cannot load the policy {}: {e}", policy_path.display()))?;
    let text = policy_fll(&policy)?;
    write_atomic(out, text.as_bytes())?;
    println!(
        "wrote {} ({} rules; inputs m, m, rad: the blocker in the {:?} frame, then the defender in the disk frame)",
        out.display(),
        policy.rules(),
        policy.state.frame
    );
    Ok(())
}
