//! The one parallel engine of the crate: evaluation trials and training replicas both run on it.
//!
//! Item `i` goes to worker `i % threads` and each worker takes its items in order, so what an item
//! sees (its own state, the shared flags it reads between items) and the order of the results do not
//! depend on the thread count; results come back in item order.

use crate::error::LabError;

/// One worker's items (index and item, in order) until the worker, or the caller, takes them.
type LaneCell<T> = std::sync::Mutex<Option<Vec<(usize, T)>>>;

/// Applies `job(index, item)` to every item on `threads` scoped worker threads (at least 1, at most
/// one per item) and returns the results in item order. Items of workers the system refuses to start
/// run on the calling thread, with the same results.
///
/// # Errors
/// [`LabError::WorkerPanicked`] naming `task` if a worker panicked (the other workers finish their
/// items first).
pub(crate) fn map_in_order<T, R, F>(
    items: Vec<T>,
    threads: usize,
    task: &'static str,
    job: F,
) -> Result<Vec<R>, LabError>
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
    // Each lane waits in its own cell for its worker. When the system refuses to start a worker (too
    // many threads, no room for a stack), the caller plays that lane and the rest instead of
    // panicking; a lane's results do not depend on which thread plays it.
    let waiting: Vec<LaneCell<T>> = lanes
        .into_iter()
        .map(|lane| std::sync::Mutex::new(Some(lane)))
        .collect();
    let play = |cell: &LaneCell<T>| -> Vec<(usize, R)> {
        let lane = cell
            .lock()
            .ok()
            .and_then(|mut l| l.take())
            .unwrap_or_default();
        lane.into_iter()
            .map(|(i, item)| (i, job(i, item)))
            .collect()
    };
    std::thread::scope(|scope| {
        let play = &play;
        let handles: Vec<_> = waiting
            .iter()
            .map_while(|cell| {
                std::thread::Builder::new()
                    .spawn_scoped(scope, move || play(cell))
                    .ok()
            })
            .collect();
        // The first refusal stops the spawning; the caller plays that lane and every later one.
        let refused = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            waiting[handles.len()..]
                .iter()
                .flat_map(play)
                .collect::<Vec<_>>()
        }));
        let joined = handles.into_iter().map(|handle| handle.join());
        for outcome in std::iter::once(refused).chain(joined) {
            match outcome {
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
        return Err(LabError::WorkerPanicked { task });
    }
    slots
        .into_iter()
        .map(|slot| slot.ok_or(LabError::Internal("a worker lost a result")))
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
            LabError::WorkerPanicked { task: "evaluation" }
        ));
    }
}
