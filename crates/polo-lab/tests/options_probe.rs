//! Each fixed option of the blocker's default option set against the hand-coded interceptor, paired on
//! the first 300 tuning seeds: a probe (no value from it enters the option set, the ranges or a learner).

use polo_lab::evaluation::{PairedComparison, TUNING_SEEDS, play_brains};
use strategies::blocker::options::{
    FixedOption, INTERCEPTOR_OPTION, OptionSet, OptionsBlocker, OptionsConfig,
};
use strategies::blocker::{InterceptorBlocker, InterceptorConfig};
use strategies::game::GameConfig;

/// The probe of `docs/blocker.md`, "Options and the fuzzy option controller": each fixed option
/// against the interceptor on the first 300 tuning seeds, paired. Prints the table; asserts only that
/// the fixed interceptor option ties the interceptor on every seed.
///
/// `cargo test -p strategies --test blocker_options -- --ignored --nocapture fixed_option_probe` (the test
/// profile is optimised)
#[test]
#[ignore = "probe: about 3000 trials"]
fn fixed_option_probe() {
    let game = GameConfig::default();
    let seeds = TUNING_SEEDS.start..TUNING_SEEDS.start + 300;
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(2);
    let interceptor = play_brains(&game, seeds.clone(), threads, &|| {
        Ok(Box::new(InterceptorBlocker::new(
            InterceptorConfig::default(),
        )?))
    })
    .unwrap();
    let base = interceptor.iter().filter(|r| r.won()).count();
    println!("| option | win rate | paired difference (95% interval) | McNemar p |");
    println!("|---|---|---|---|");
    println!(
        "| interceptor (InterceptorBlocker) | {:.3} | | |",
        base as f64 / 300.0
    );
    for (index, option) in OptionSet::default().options().iter().enumerate() {
        let results = play_brains(&game, seeds.clone(), threads, &|| {
            Ok(Box::new(OptionsBlocker::new(
                OptionsConfig::default(),
                Box::new(FixedOption(index)),
                &game,
            )?))
        })
        .unwrap();
        let c =
            PairedComparison::new(&option.name(), &results, "interceptor", &interceptor).unwrap();
        let wins = results.iter().filter(|r| r.won()).count();
        let p = if c.mcnemar_p < 0.001 {
            "< 0.001".to_owned()
        } else {
            format!("{:.3}", c.mcnemar_p)
        };
        println!(
            "| always {} | {:.3} | {:+.3} ({:+.3}, {:+.3}) | {p} |",
            option.name(),
            wins as f64 / 300.0,
            c.difference,
            c.ci95.0,
            c.ci95.1,
        );
        if index == INTERCEPTOR_OPTION {
            assert_eq!((c.first_only, c.second_only), (0, 0));
        }
    }
}
