//! `cargo xtask probe`: the interceptor's hand-written neighbours (`InterceptorVariant::family`) or
//! their combinations (`InterceptorVariant::combinations`), each paired with the interceptor on the
//! same seeds, with the smallest difference the test could detect.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use polo_lab::study::probe;
use polo_report::{eval_table, paired_table, write_atomic};
use strategies::blocker::InterceptorVariant;
use strategies::game::GameConfig;

use crate::common::{TaskResult, thread_count};
use crate::study::{SeedRange, seeds_of};

/// The blockers a probe plays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Family {
    /// `InterceptorVariant::family`: one change at a time.
    Neighbours,
    /// `InterceptorVariant::combinations`: support distance x lateral shift x standoff.
    Combinations,
}

/// Options of `cargo xtask probe`.
#[derive(Debug, Args)]
pub struct ProbeArgs {
    /// Evaluation seed range.
    #[arg(long, value_enum, default_value_t = SeedRange::Tuning)]
    pub range: SeedRange,
    /// Which blockers: the interceptor's neighbours (one change at a time) or the combinations of
    /// pushing, the lateral shift and the standoff.
    #[arg(long, value_enum, default_value_t = Family::Neighbours)]
    pub family: Family,
    /// Trials per blocker (at most the range's 1000).
    #[arg(long, default_value_t = 1000)]
    pub trials: u64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write the tables to this Markdown file as well.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the task.
pub fn run(args: &ProbeArgs) -> TaskResult {
    let seeds = seeds_of(args.range, args.trials)?;
    let threads = thread_count(args.threads)?;
    let family = match args.family {
        Family::Neighbours => InterceptorVariant::family(),
        Family::Combinations => InterceptorVariant::combinations(),
    };
    println!(
        "probe of {} blockers on seeds {}..{} ({:?} range), {threads} threads",
        family.len(),
        seeds.start,
        seeds.end,
        args.range
    );
    let started = Instant::now();
    let rows = probe(
        &GameConfig::default(),
        &family,
        seeds.clone(),
        threads,
        &|name| {
            println!("  playing {name}");
        },
    )?;
    let evals: Vec<_> = rows.iter().map(|r| r.row.clone()).collect();
    let pairs: Vec<_> = rows.iter().map(|r| r.vs_interceptor.clone()).collect();
    let (rows_table, pairs_table) = (eval_table(&evals)?, paired_table(&pairs[1..])?);
    println!("\n{}\n{}", rows_table.to_text(), pairs_table.to_text());
    if let Some(out) = &args.out {
        let markdown = format!(
            "Interceptor {:?}, {} trials per blocker on the {:?} seed range ({}..{}).\n\n{}\n{}",
            args.family,
            args.trials,
            args.range,
            seeds.start,
            seeds.end,
            rows_table.to_markdown(),
            pairs_table.to_markdown()
        );
        write_atomic(out, markdown.as_bytes())?;
        println!("wrote {}", out.display());
    }
    println!("done in {:.0} s", started.elapsed().as_secs_f64());
    Ok(())
}
