//! Training replicas in parallel: one [`Trainer`] per seed, replica `i` on worker `i % threads`, so
//! each replica's trials run in order on one thread and the results do not depend on the thread
//! count. A stop flag ends every replica after its trial in progress; a periodic checkpoint hook
//! runs after every N-th trial of a replica.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::LabError;
use crate::parallel::map_in_order;
use crate::training::{TrainConfig, Trainer, TrialSummary};
use strategies::blocker::Policy;

/// How [`run_replicas`] runs.
#[derive(Clone, Copy, Debug)]
pub struct ReplicaOptions<'a> {
    /// Worker threads (at least 1; more than the replicas are not used).
    pub threads: usize,
    /// Set from outside (a signal handler) to stop every replica after its trial in progress.
    pub stop: &'a AtomicBool,
    /// Trials between two periodic checkpoints of a replica; 0 = none.
    pub checkpoint_every: usize,
}

/// Called after every trial with the replica's index (from the worker threads, so in no particular
/// order across replicas).
pub type OnTrial<'a> = &'a (dyn Fn(usize, &TrialSummary) + Sync);
/// Called with a replica after every `checkpoint_every`-th of its trials (unless it just finished).
pub type OnCheckpoint<'a> = &'a (dyn Fn(&Trainer) -> Result<(), LabError> + Sync);

/// Plays every replica to its end, or until `options.stop` is set or a replica fails (the others then
/// stop after their trial in progress). Returns the error of the first failing replica in replica
/// order; every trainer keeps the trials it finished.
pub fn run_replicas(
    trainers: &mut [Trainer],
    options: &ReplicaOptions<'_>,
    on_trial: OnTrial<'_>,
    on_checkpoint: OnCheckpoint<'_>,
) -> Result<(), LabError> {
    if options.threads == 0 {
        return Err(LabError::ZeroCount { name: "threads" });
    }
    // Threads the replicas leave idle go to each replica's policy selection.
    let spare = (options.threads / trainers.len().max(1)).max(1);
    for trainer in trainers.iter_mut() {
        trainer.set_search_threads(spare);
    }
    let failed = AtomicBool::new(false);
    map_in_order(
        trainers.iter_mut().collect(),
        options.threads,
        "training",
        |index, trainer| {
            let result = run_one(index, trainer, options, &failed, on_trial, on_checkpoint);
            if result.is_err() {
                failed.store(true, Ordering::SeqCst);
            }
            result
        },
    )?
    .into_iter()
    .collect()
}

fn run_one(
    index: usize,
    trainer: &mut Trainer,
    options: &ReplicaOptions<'_>,
    failed: &AtomicBool,
    on_trial: OnTrial<'_>,
    on_checkpoint: OnCheckpoint<'_>,
) -> Result<(), LabError> {
    let stopped = || options.stop.load(Ordering::SeqCst) || failed.load(Ordering::SeqCst);
    while !trainer.finished() && !stopped() {
        let summary = trainer.run_trial()?;
        on_trial(index, &summary);
        let done = trainer.history().len();
        if options.checkpoint_every > 0
            && done.is_multiple_of(options.checkpoint_every)
            && !trainer.finished()
        {
            on_checkpoint(trainer)?;
        }
    }
    Ok(())
}

/// Trains one replica per seed in `seeds` (the configuration's seed replaced by each), on `threads`
/// threads, calling `on_trial(replica index, summary)` after every trial. Results come back in seed
/// order and are identical to training the replicas one after the other.
///
/// # Errors
/// Duplicate or missing seeds, an invalid configuration, or the first failing replica's error.
pub fn train_replicas(
    cfg: &TrainConfig,
    seeds: &[u64],
    threads: usize,
    on_trial: OnTrial<'_>,
) -> Result<Vec<(Policy, Vec<TrialSummary>)>, LabError> {
    crate::run_folder::check_seeds(seeds)?;
    let mut trainers = seeds
        .iter()
        .map(|&seed| {
            Trainer::new(TrainConfig {
                seed,
                ..cfg.clone()
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let stop = AtomicBool::new(false);
    let options = ReplicaOptions {
        threads,
        stop: &stop,
        checkpoint_every: 0,
    };
    run_replicas(&mut trainers, &options, on_trial, &|_| Ok(()))?;
    trainers
        .into_iter()
        .map(|t| Ok((t.policy()?, t.history().to_vec())))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::training::Variant;
    use std::sync::Mutex;
    use std::sync::atomic::AtomicUsize;
    use strategies::game::GameConfig;

    fn short_config() -> TrainConfig {
        let game = GameConfig {
            max_steps: 30,
            ..GameConfig::default()
        };
        TrainConfig::new(game, 4, 7, Variant::Paper)
    }

    fn trainers(seeds: &[u64]) -> Vec<Trainer> {
        seeds
            .iter()
            .map(|&seed| {
                Trainer::new(TrainConfig {
                    seed,
                    ..short_config()
                })
                .unwrap()
            })
            .collect()
    }

    #[test]
    fn thread_count_does_not_change_results_and_checkpoints_come_every_n_trials() {
        let stop = AtomicBool::new(false);
        let mut runs = Vec::new();
        for threads in [1, 2, 3] {
            let mut ts = trainers(&[7, 8, 9]);
            let trials = AtomicUsize::new(0);
            let saved = Mutex::new(Vec::new());
            let options = ReplicaOptions {
                threads,
                stop: &stop,
                checkpoint_every: 3,
            };
            run_replicas(
                &mut ts,
                &options,
                &|_, _| {
                    trials.fetch_add(1, Ordering::SeqCst);
                },
                &|t| {
                    saved
                        .lock()
                        .unwrap()
                        .push((t.config().seed, t.history().len()));
                    Ok(())
                },
            )
            .unwrap();
            assert_eq!(trials.load(Ordering::SeqCst), 12);
            let mut saved = saved.into_inner().unwrap();
            saved.sort_unstable();
            assert_eq!(saved, vec![(7, 3), (8, 3), (9, 3)]);
            runs.push(
                ts.iter()
                    .map(|t| (t.policy().unwrap(), t.history().to_vec()))
                    .collect::<Vec<_>>(),
            );
        }
        assert_eq!(runs[0], runs[1]);
        assert_eq!(runs[0], runs[2]);
    }

    #[test]
    fn stop_flag_halts_before_the_next_trial_and_zero_threads_is_an_error() {
        let mut ts = trainers(&[7]);
        let stop = AtomicBool::new(true);
        let mut options = ReplicaOptions {
            threads: 1,
            stop: &stop,
            checkpoint_every: 0,
        };
        run_replicas(&mut ts, &options, &|_, _| {}, &|_| Ok(())).unwrap();
        assert!(ts[0].history().is_empty());
        options.threads = 0;
        assert!(run_replicas(&mut ts, &options, &|_, _| {}, &|_| Ok(())).is_err());
    }

    #[test]
    fn a_failing_checkpoint_stops_the_run_with_its_error() {
        let mut ts = trainers(&[7, 8]);
        let stop = AtomicBool::new(false);
        let options = ReplicaOptions {
            threads: 1,
            stop: &stop,
            checkpoint_every: 1,
        };
        let err = run_replicas(&mut ts, &options, &|_, _| {}, &|_| {
            Err(LabError::io(
                std::path::Path::new("ckpt"),
                std::io::Error::other("disk full"),
            ))
        })
        .unwrap_err();
        assert!(err.to_string().contains("disk full"));
        assert_eq!(ts[0].history().len(), 1);
        assert!(ts[1].history().is_empty(), "the other replica stopped");
    }

    #[test]
    fn duplicate_seeds_are_refused() {
        let err = train_replicas(&short_config(), &[1, 1], 1, &|_, _| {}).unwrap_err();
        assert!(err.to_string().contains("more than once"), "{err}");
    }
}
