//! The one parallel engine of the crate: evaluation trials and training replicas both run on it.
//!
//! Item `i` goes to worker `i % threads` and each worker takes its items in order, so what an item
//! sees (its own state, the shared flags it reads between items) and the order of the results do not
//! depend on the thread count; results come back in item order.

use crate::error::StrategyError;

/// Applies `job(index, item)` to every item on `threads` scoped worker threads (at least 1, at most
/// one per item) and returns the results in item order.
///
/// # Errors
/// [`StrategyError::WorkerPanicked`] naming `task` if a worker panicked (the other workers finish their
/// items first).
pub(crate) fn map_in_order<T, R, F>(
    items: Vec<T>,
    threads: usize,
    task: &'static str,
    job: F,
) -> Result<Vec<R>, StrategyError>
where
    T: Send,
    R: Send,
    F: Fn(usize, T) -> R + Sync,
{
    let n = items.len();
    let threads = threads.clamp(1, n.max(1));
    let mut lanes: Vec<Vec<(usize, T)>> = (0..threads).map(|_| Vec::new()).collect();
    for (i, item) in items.into_iter().enumerate() {
        lanes[i % threads].push((i, item));
    }
    let mut slots: Vec<Option<R>> = (0..n).map(|_| None).collect();
    let mut panicked = false;
    std::thread::scope(|scope| {
        let job = &job;
        let handles: Vec<_> = lanes
            .into_iter()
            .map(|lane| {
                scope.spawn(move || {
                    lane.into_iter()
                        .map(|(i, item)| (i, job(i, item)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for handle in handles {
            match handle.join() {
                Ok(done) => {
                    for (i, result) in done {
                        slots[i] = Some(result);
                    }
                }
                Err(_) => panicked = true,
            }
        }
    });
    if panicked {
        return Err(StrategyError::WorkerPanicked { task });
    }
    slots
        .into_iter()
        .map(|slot| slot.ok_or(StrategyError::Internal("a worker lost a result")))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_item_order() {
        let items: Vec<u64> = (0..37).collect();
        for threads in 1..5 {
            let out = map_in_order(items.clone(), threads, "test", |_, x| x * x).unwrap();
            assert_eq!(out, items.iter().map(|x| x * x).collect::<Vec<_>>());
        }
        // Every item runs; the first failure in item order is the one a caller reports.
        let results = map_in_order(items, 3, "test", |_, x| {
            if x == 5 || x == 9 { Err(x) } else { Ok(x) }
        })
        .unwrap();
        assert_eq!(results.into_iter().collect::<Result<Vec<_>, _>>(), Err(5));
    }

    #[test]
    fn item_i_runs_on_worker_i_mod_threads() {
        let out = map_in_order((0..10).collect(), 3, "test", |i, x: usize| {
            (i, x, std::thread::current().id())
        })
        .unwrap();
        for (i, x, worker) in &out {
            assert_eq!(i, x);
            assert_eq!(*worker, out[i % 3].2);
        }
    }

    #[test]
    fn a_panicking_worker_is_an_error() {
        let err = map_in_order(vec![1, 2, 3], 2, "evaluation", |_, x: i32| {
            assert!(x != 2, "boom");
            x
        })
        .unwrap_err();
        assert!(matches!(
            err,
            StrategyError::WorkerPanicked { task: "evaluation" }
        ));
    }
}
