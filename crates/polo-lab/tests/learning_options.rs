//! The learning options of issue "learning that matters": conservative rules, the controls, the
//! debounced crossing, the potential-based shaping as the learner receives it, failing controllers,
//! and the multi-seed study.

use polo_lab::LabError;
use polo_lab::evaluation::{evaluate, play};
use polo_lab::study::{LearningCurve, StudyBaseline, StudySummary};
use polo_lab::training::{Preset, TrainConfig, Trainer};
use polo_sim::{FishCommand, Observation, Snapshot, World, WorldConfig};
use rand::rngs::Xoshiro256PlusPlus;
use rl::{Learner, QTable};
use strategies::StrategyError;
use strategies::blocker::{
    BlockerKind, Credit, CrossingDebounce, HeadingActionConfig, JOINT_STATES, LearningBlocker,
    LearningSetup, Policy, RuleBuilding, StateConfig, StateEncoder, Variant,
};
use strategies::game::{GameConfig, run_trial};
use strategies::player::{BlockerBrain, StepFeedback};
use strategies::reward::{RewardConfig, approach_potential, snapshot_scene};

const FORWARD: usize = 2;

fn table_with(state: usize, values: [f64; 5], visits: u64) -> QTable {
    let mut q = QTable::new(JOINT_STATES, 5).unwrap();
    for (a, v) in values.iter().enumerate() {
        for _ in 0..visits {
            q.add(state, a, 0.0).unwrap();
        }
        q.set(state, a, *v).unwrap();
    }
    q
}

#[test]
fn conservative_rules_depart_from_forward_only_on_evidence() {
    let greedy_left = [0.0, 0.9, 0.5, 0.1, 0.0];
    let q = table_with(7, greedy_left, 12);
    let conservative = RuleBuilding::Conservative {
        min_visits: 10,
        margin: 0.2,
    };
    assert_eq!(conservative.rule(&q, 7).unwrap(), Some(1), "gap 0.4 > 0.2");
    assert_eq!(RuleBuilding::Greedy.rule(&q, 7).unwrap(), Some(1));
    let wide = RuleBuilding::Conservative {
        min_visits: 10,
        margin: 0.5,
    };
    assert_eq!(
        wide.rule(&q, 7).unwrap(),
        Some(FORWARD as u8),
        "gap below the margin"
    );
    let few = table_with(7, greedy_left, 3);
    assert_eq!(
        conservative.rule(&few, 7).unwrap(),
        Some(FORWARD as u8),
        "too few visits"
    );
    assert_eq!(
        conservative.rule(&q, 8).unwrap(),
        None,
        "never visited: no rule"
    );
    assert!("conservative:0:0.1".parse::<RuleBuilding>().is_err());
    assert_eq!(
        "greedy".parse::<RuleBuilding>().unwrap(),
        RuleBuilding::Greedy
    );
}

fn default_policy(greedy: Vec<Option<u8>>) -> Policy {
    Policy {
        greedy,
        state: StateConfig::default(),
        heading: HeadingActionConfig::default(),
        gate: glam::DVec2::new(1.5, 0.0),
        support: None,
        block_lateral: 0.0,
    }
}

#[test]
fn the_controls_keep_the_rule_set_and_forward_is_the_interceptor() {
    let greedy: Vec<Option<u8>> = (0..JOINT_STATES)
        .map(|s| (s % 3 != 0).then_some((s % 5) as u8))
        .collect();
    let policy = default_policy(greedy.clone());
    let shuffled = policy.shuffled(9);
    assert_eq!(shuffled.rules(), policy.rules());
    let counts = |p: &Policy| {
        let mut c = [0usize; 5];
        p.greedy
            .iter()
            .flatten()
            .for_each(|&a| c[usize::from(a)] += 1);
        c
    };
    assert_eq!(counts(&shuffled), counts(&policy));
    assert_ne!(shuffled.greedy, policy.greedy);
    assert!(
        shuffled
            .greedy
            .iter()
            .zip(&greedy)
            .all(|(a, b)| a.is_some() == b.is_some())
    );
    let forward = policy.forward_everywhere();
    assert_eq!(forward.departures(), 0);
    assert_eq!(forward.rules(), JOINT_STATES);
    // FORWARD through the controller plays exactly the hand-coded interceptor's trials.
    let game = GameConfig {
        max_steps: 600,
        ..GameConfig::default()
    };
    let seeds = 1_000_000..1_000_006;
    let via_controller =
        play(&game, BlockerKind::Forward, Some(&policy), seeds.clone(), 2).unwrap();
    let hand = play(&game, BlockerKind::HandCoded, None, seeds, 2).unwrap();
    assert_eq!(via_controller, hand);
}

#[test]
fn crossings_are_debounced_and_capped() {
    let mut d = CrossingDebounce::new(20, 3);
    assert!(d.credit(5, true));
    assert!(!d.credit(6, true), "inside the cooldown");
    assert!(!d.credit(25, true), "20 steps later is still inside");
    assert!(d.credit(26, true));
    assert!(!d.credit(40, false));
    assert!(d.credit(100, true));
    assert!(!d.credit(500, true), "at most three per trial");
    assert_eq!(d.credited(), 3);
    // Wiggling back and forth every step earns one crossing per cooldown at most.
    let mut wiggle = CrossingDebounce::new(20, u32::MAX);
    let earned = (1..=3000).filter(|&s| wiggle.credit(s, true)).count();
    assert_eq!(earned, 3000 / 21 + 1);
}

/// Records the first and last true snapshots the game feeds the brain it wraps.
struct Recorder<'b> {
    inner: &'b mut dyn BlockerBrain,
    first: Option<Snapshot>,
    last: Option<Snapshot>,
}

impl BlockerBrain for Recorder<'_> {
    fn act(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        self.inner.act(obs, rng)
    }
    fn feedback(&mut self, step: &StepFeedback<'_>) -> Result<(), StrategyError> {
        self.first.get_or_insert(*step.before);
        self.last = Some(*step.after);
        self.inner.feedback(step)
    }
    fn end_trial(&mut self) {
        self.inner.end_trial();
    }
}

#[test]
fn the_shaping_the_learner_receives_telescopes_over_a_trial() {
    // Only the approach shaping, gamma 1 per step: the trial's shaping is Phi(last) - Phi(first).
    let reward = RewardConfig {
        cross_between: 0.0,
        defender_turned_away: 0.0,
        defender_holds_disk: 0.0,
        goal: 0.0,
        blocker_touches_disk: 0.0,
        approach_defender: 1.0,
        ..RewardConfig::default()
    };
    let game = GameConfig {
        max_steps: 200,
        reward: reward.clone(),
        ..GameConfig::default()
    };
    let mut cfg = TrainConfig::preset(Preset::Default, game.clone(), 10, 3);
    cfg.learner.gamma = rl::Schedule::constant(1.0);
    let mut learner = Learner::new(cfg.learner_config()).unwrap();
    let encoder = StateEncoder::new(cfg.state.clone()).unwrap();
    let setup = LearningSetup {
        heading: cfg.heading.clone(),
        gate: cfg.gate(),
        variant: Variant::Paper,
        credit: Credit::SemiMarkov,
        n_step: 2,
        reward: reward.clone(),
        act_through: None,
        support: None,
        block_lateral: 0.0,
    };
    let mut brain = LearningBlocker::new(&mut learner, &encoder, &setup).unwrap();
    let mut recorder = Recorder {
        inner: &mut brain,
        first: None,
        last: None,
    };
    let report = run_trial(&game, &mut recorder, 1_000_003, false).unwrap();
    let (first, last) = (recorder.first.unwrap(), recorder.last.unwrap());
    let rewards = brain.last_trial_rewards();
    // A goal is terminal: nothing follows it, its potential is 0.
    let last_potential = if report.outcome.is_goal() {
        0.0
    } else {
        approach_potential(&reward, &snapshot_scene(&last))
    };
    let expected = last_potential - approach_potential(&reward, &snapshot_scene(&first));
    assert!(
        expected.abs() > 1e-6,
        "the blocker moved relative to the point"
    );
    assert!(
        (rewards.total - expected).abs() < 1e-9,
        "{} vs {expected}",
        rewards.total
    );
    assert_eq!(rewards.paper, 0.0);
}

#[test]
fn a_failing_learned_controller_fails_the_evaluation_with_a_typed_error() {
    // A policy whose gate is where the disk starts: the disk frame is undefined on the first step.
    let game = GameConfig {
        world: WorldConfig::calm(),
        ..GameConfig::default()
    };
    let seed = 1_000_000;
    let mut world = World::new(game.world.clone()).unwrap();
    world.reset(seed);
    let disk = world.snapshot().observed.disk;
    let mut policy = default_policy(vec![Some(FORWARD as u8); JOINT_STATES]);
    policy.gate = disk;
    let err = evaluate(
        &game,
        BlockerKind::Learned,
        Some(&policy),
        seed..seed + 1,
        1,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            LabError::Strategy(StrategyError::CoincidentPoints { .. })
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("coincides"), "{err}");
}

#[test]
fn a_small_study_counts_its_replicas_consistently() {
    let game = GameConfig {
        max_steps: 150,
        ..GameConfig::default()
    };
    let mut baseline = StudyBaseline::new(game.clone(), 1_000_000..1_000_012, 2).unwrap();
    let mut studies = Vec::new();
    for seed in [1, 2] {
        let mut trainer =
            Trainer::new(TrainConfig::preset(Preset::Default, game.clone(), 4, seed)).unwrap();
        trainer.run_to_end(&mut |_| {}).unwrap();
        let policy = trainer.policy().unwrap();
        let curve = LearningCurve::from_history(trainer.history(), game.max_steps);
        let study = baseline.study(seed, &policy, &curve).unwrap();
        assert_eq!(study.vs_handcoded.trials, 12);
        // FORWARD through the controller is the interceptor: the two comparisons agree exactly.
        assert_eq!(study.vs_forward.difference, study.vs_handcoded.difference);
        studies.push(study);
    }
    let summary = StudySummary::new(&baseline, &studies).unwrap();
    assert_eq!(summary.replicas, 2);
    assert!(summary.beat_handcoded <= 2 && summary.beat_controls <= summary.beat_handcoded);
    let mean = studies
        .iter()
        .map(|s| s.vs_handcoded.difference)
        .sum::<f64>()
        / 2.0;
    assert!((summary.mean_difference - mean).abs() < 1e-15);
    assert!(StudySummary::new(&baseline, &[]).is_err());
    let short = LearningCurve::default();
    assert!(baseline.study(1, &studies_policy(), &short).is_err());
}

/// The study plays each distinct policy once and reuses its trials: what it reports must be what
/// playing every row afresh gives, for a replica met first and for one met again.
#[test]
fn a_study_reports_what_playing_each_row_afresh_gives() {
    let game = GameConfig {
        max_steps: 200,
        ..GameConfig::default()
    };
    let seeds = 1_000_000..1_000_010;
    let departing = default_policy(
        (0..JOINT_STATES)
            .map(|s| Some(if s % 4 == 0 { 0 } else { FORWARD as u8 }))
            .collect(),
    );
    let shifted = Policy {
        block_lateral: 0.1,
        ..departing.clone()
    };
    let curve = LearningCurve {
        total_reward: vec![0.0, 1.0, 0.5],
        paper_reward: vec![0.0, 1.0, 0.5],
        steps_to_win: vec![200, 150, 100],
    };
    let mut baseline = StudyBaseline::new(game.clone(), seeds.clone(), 2).unwrap();
    let mut studies = Vec::new();
    for (policy, index) in [(&departing, 0), (&shifted, 1), (&departing, 0)] {
        let study = baseline.study(1, policy, &curve).unwrap();
        assert_eq!(study.policy_index, index);
        let fresh = |kind| play(&game, kind, Some(policy), seeds.clone(), 1).unwrap();
        let learned = fresh(BlockerKind::Learned);
        let handcoded = play(&game, BlockerKind::HandCoded, None, seeds.clone(), 1).unwrap();
        let pair = |other: &[polo_lab::evaluation::TrialResult], name: &str| {
            polo_lab::evaluation::PairedComparison::new("learned", &learned, name, other).unwrap()
        };
        assert_eq!(
            study.learned.wins,
            learned.iter().filter(|t| t.won()).count() as u64
        );
        assert_eq!(study.vs_handcoded, pair(&handcoded, "handcoded"));
        assert_eq!(
            study.vs_forward,
            pair(&fresh(BlockerKind::Forward), "forward")
        );
        assert_eq!(
            study.vs_shuffled,
            pair(&fresh(BlockerKind::Shuffled), "shuffled")
        );
        assert_eq!(study.block_lateral, policy.block_lateral);
        studies.push(study);
    }
    let summary = StudySummary::new(&baseline, &studies).unwrap();
    assert_eq!(summary.replicas, 3);
    assert_eq!(summary.distinct_policies, 2);
    assert_eq!(
        StudySummary::new(&baseline, &studies[..1])
            .unwrap()
            .distinct_policies,
        1
    );
}

fn studies_policy() -> Policy {
    default_policy(vec![Some(FORWARD as u8); JOINT_STATES])
}

/// Acting through the rules: with greedy exploration, a FORWARD prior (so a state not yet visited, which
/// has no rule and plays as drawn, draws FORWARD) and rules that never depart from FORWARD (no state can
/// gather a million visits), every training decision plays FORWARD, so every training trial is the
/// interceptor's trial on the same seed. Without the prior and the rules, training plays otherwise.
#[test]
fn training_through_the_rules_plays_the_controller_it_builds() {
    let game = GameConfig {
        max_steps: 400,
        ..GameConfig::default()
    };
    let mut config = TrainConfig::preset(Preset::Default, game.clone(), 8, 11);
    assert!(
        config.learner.act_through_rules,
        "the default preset acts through its rules"
    );
    config.search = None;
    config.learner.exploration = rl::Exploration::Greedy;
    config.learner.forward_prior = 1.0;
    config.learner.rules = RuleBuilding::Conservative {
        min_visits: 1_000_000,
        margin: 0.5,
    };
    let interceptor = |seed| {
        let mut brain = strategies::blocker::InterceptorBlocker::new(Default::default()).unwrap();
        let report = run_trial(&game, &mut brain, seed, false).unwrap();
        (report.outcome, report.steps)
    };
    let mut through = Trainer::new(config.clone()).unwrap();
    through.run_to_end(&mut |_| {}).unwrap();
    for trial in through.history() {
        assert_eq!((trial.outcome, trial.steps), interceptor(trial.seed));
    }
    config.learner.act_through_rules = false;
    config.learner.forward_prior = 0.0;
    let mut greedy = Trainer::new(config).unwrap();
    greedy.run_to_end(&mut |_| {}).unwrap();
    let differs = greedy
        .history()
        .iter()
        .any(|t| (t.outcome, t.steps) != interceptor(t.seed));
    assert!(
        differs,
        "the table's greedy actions played exactly the interceptor"
    );
}
