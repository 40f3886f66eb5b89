//! `fishpolo._core`: the native half of the Python package `fishpolo` (PyO3).
//!
//! The Python classes in `python/fishpolo` (Gymnasium's `BlockerEnv`, the vector form, PettingZoo's
//! parallel environment) are thin: every game rule, reward and observation comes from
//! [`strategies::env::Match`], and this crate only converts between Python / numpy values and the Rust
//! types, validates actions, releases the GIL while worlds step and rasterises frames.
//!
//! Errors never panic: bad settings and actions raise `ValueError` (or `TypeError` from PyO3's own
//! conversions), missing or corrupt policy files `OSError` / `ValueError`.

mod core;
mod error;
mod game;
mod policy;
mod render;
mod study;
mod vector;

use pyo3::prelude::*;

/// The native module `fishpolo._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    m.add("OBSERVATION_LEN", strategies::env::OBSERVATION_LEN)?;
    m.add(
        "OBSERVATION_NAMES",
        strategies::env::OBSERVATION_NAMES.to_vec(),
    )?;
    m.add("MAX_VECTOR_WORLDS", vector::MAX_WORLDS)?;
    m.add("MAX_FRAME_SIDE", render::MAX_SIDE)?;
    m.add("PRIMITIVE_ACTIONS", strategies::env::PRIMITIVE_ACTIONS)?;
    m.add("BLOCKER_ACTIONS", strategies::blocker::BLOCKER_ACTIONS)?;
    let (low, high) = strategies::blocker::heading::HEADING_CHANGE_RANGE;
    m.add("HEADING_CHANGE_RANGE", (low, high))?;
    m.add(
        "HEADING_CHANGES",
        strategies::blocker::HeadingAction::ALL
            .iter()
            .map(|a| a.heading_change())
            .collect::<Vec<_>>(),
    )?;
    m.add(
        "HELD_OUT_SEED_BASE",
        polo_lab::evaluation::HELD_OUT_SEED_BASE,
    )?;
    m.add("MAX_TRIALS", polo_lab::evaluation::MAX_TRIALS)?;
    m.add_function(wrap_pyfunction!(core::observation_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(game::run_trial, m)?)?;
    m.add_function(wrap_pyfunction!(game::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(game::compare, m)?)?;
    m.add_function(wrap_pyfunction!(game::wilson_interval, m)?)?;
    m.add_function(wrap_pyfunction!(policy::load_policy, m)?)?;
    m.add_function(wrap_pyfunction!(policy::train_policy, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_manifest, m)?)?;
    m.add_function(wrap_pyfunction!(study::train_replica, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_replica, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_report, m)?)?;
    m.add_function(wrap_pyfunction!(study::probe_family, m)?)?;
    m.add_function(wrap_pyfunction!(study::probe_candidate, m)?)?;
    m.add_function(wrap_pyfunction!(study::probe_report, m)?)?;
    m.add_function(wrap_pyfunction!(study::evaluate_policy, m)?)?;
    m.add_function(wrap_pyfunction!(study::replica_dir, m)?)?;
    m.add_function(wrap_pyfunction!(study::write_atomic, m)?)?;
    m.add("REPLICA_FILES", study::REPLICA_FILES.to_vec())?;
    m.add_class::<core::Core>()?;
    m.add_class::<study::StudyFolder>()?;
    m.add_class::<vector::VectorCore>()?;
    m.add_class::<policy::LearnedPolicy>()?;
    Ok(())
}
