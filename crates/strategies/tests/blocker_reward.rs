//! Reward signs on constructed situations (paper section IV-B, item 4).

use glam::DVec2;
use strategies::blocker::{
    RewardConfig, RewardEvents, RewardScene, scene_reward, scene_reward_terms,
};
use strategies::reward::{approach_potential, scene_blocking_point};

/// Defender at (1, 0) facing the disk at the origin; blocker far away on the left.
fn quiet_scene() -> RewardScene {
    RewardScene {
        blocker: DVec2::new(-1.0, 0.8),
        defender: DVec2::new(1.0, 0.0),
        defender_heading: std::f64::consts::PI,
        disk: DVec2::ZERO,
    }
}

#[test]
fn nothing_happening_gives_zero() {
    let cfg = RewardConfig::default();
    let s = quiet_scene();
    assert_eq!(scene_reward(&cfg, &s, &s, &RewardEvents::default()), 0.0);
}

#[test]
fn crossing_between_defender_and_disk_is_positive() {
    let cfg = RewardConfig::default();
    let mut before = quiet_scene();
    before.blocker = DVec2::new(0.5, 0.05);
    let mut after = before;
    after.blocker = DVec2::new(0.5, -0.05);
    let terms = scene_reward_terms(&cfg, &before, &after, &RewardEvents::default());
    assert!(terms.crossed_between > 0.0);
    assert!(scene_reward(&cfg, &before, &after, &RewardEvents::default()) > 0.0);
    // And back again: crossing in either direction counts.
    assert!(scene_reward(&cfg, &after, &before, &RewardEvents::default()) > 0.0);
}

#[test]
fn crossing_the_line_beyond_the_segment_is_not_rewarded() {
    let cfg = RewardConfig::default();
    let mut before = quiet_scene();
    // Behind the disk (x < 0) and behind the defender (x > 1): on the line but not between.
    for x in [-0.4, 1.4] {
        before.blocker = DVec2::new(x, 0.05);
        let mut after = before;
        after.blocker = DVec2::new(x, -0.05);
        let terms = scene_reward_terms(&cfg, &before, &after, &RewardEvents::default());
        assert_eq!(terms.crossed_between, 0.0, "x = {x}");
    }
}

#[test]
fn forcing_the_defender_to_turn_away_is_positive() {
    let cfg = RewardConfig::default();
    let mut before = quiet_scene();
    before.blocker = DVec2::new(0.8, 0.2);
    before.defender_heading = std::f64::consts::PI - 1.0; // 1 rad off the disk
    let mut after = before;
    after.defender_heading = std::f64::consts::PI - 2.0; // facing away (> pi/2 off)
    let terms = scene_reward_terms(&cfg, &before, &after, &RewardEvents::default());
    assert!(terms.defender_turned_away > 0.0);
    assert!(scene_reward(&cfg, &before, &after, &RewardEvents::default()) > 0.0);
}

#[test]
fn a_turn_away_with_the_blocker_far_is_not_credited() {
    let cfg = RewardConfig::default();
    let mut before = quiet_scene();
    before.defender_heading = std::f64::consts::PI - 1.0;
    let mut after = before;
    after.defender_heading = std::f64::consts::PI - 2.0;
    let terms = scene_reward_terms(&cfg, &before, &after, &RewardEvents::default());
    assert_eq!(terms.defender_turned_away, 0.0);
}

#[test]
fn defender_holding_the_disk_is_negative() {
    let cfg = RewardConfig::default();
    let s = quiet_scene();
    let touch = RewardEvents {
        defender_touched_disk: true,
        ..RewardEvents::default()
    };
    assert!(scene_reward(&cfg, &s, &s, &touch) < 0.0);
    // Close enough to hold it without a reported contact.
    let mut near = s;
    near.defender = DVec2::new(0.2, 0.0);
    assert!(scene_reward(&cfg, &near, &near, &RewardEvents::default()) < 0.0);
}

#[test]
fn a_goal_is_positive_and_outweighs_the_defender_touching() {
    let cfg = RewardConfig::default();
    let s = quiet_scene();
    let goal = RewardEvents {
        defender_touched_disk: true,
        goal: true,
        blocker_touched_disk: false,
    };
    assert!(scene_reward(&cfg, &s, &s, &goal) > 0.0);
    let terms = scene_reward_terms(&cfg, &s, &s, &goal);
    assert_eq!(terms.goal, cfg.goal);
    assert_eq!(terms.total(), cfg.goal + cfg.defender_holds_disk);
}

#[test]
fn magnitudes_follow_the_config() {
    let cfg = RewardConfig {
        cross_between: 2.5,
        ..RewardConfig::default()
    };
    let mut before = quiet_scene();
    before.blocker = DVec2::new(0.5, 0.05);
    let mut after = before;
    after.blocker = DVec2::new(0.5, -0.05);
    assert_eq!(
        scene_reward(&cfg, &before, &after, &RewardEvents::default()),
        2.5
    );
}

#[test]
fn invalid_configs_are_rejected() {
    assert!(RewardConfig::default().validate().is_ok());
    let bad = [
        RewardConfig {
            goal: f64::NAN,
            ..RewardConfig::default()
        },
        RewardConfig {
            defender_holds_disk: 1.0,
            ..RewardConfig::default()
        },
        RewardConfig {
            cross_between: -1.0,
            ..RewardConfig::default()
        },
        RewardConfig {
            force_radius: 0.0,
            ..RewardConfig::default()
        },
        RewardConfig {
            turn_away_angle: 4.0,
            ..RewardConfig::default()
        },
    ];
    for cfg in bad {
        assert!(cfg.validate().is_err(), "{cfg:?}");
    }
}

/// Weights near `f64::MAX` are refused at once (training used to fail mid-run with a non-finite Q
/// update, and evaluation to report an infinite mean reward).
#[test]
fn huge_reward_weights_are_refused() {
    use strategies::StrategyError;
    use strategies::reward::MAX_REWARD;
    let huge = [
        RewardConfig {
            goal: 1e308,
            ..RewardConfig::default()
        },
        RewardConfig {
            cross_between: 2.0 * MAX_REWARD,
            ..RewardConfig::default()
        },
        RewardConfig {
            approach_defender: 1e300,
            ..RewardConfig::default()
        },
        RewardConfig {
            defender_holds_disk: -1e308,
            ..RewardConfig::default()
        },
    ];
    for cfg in huge {
        assert!(
            matches!(
                cfg.validate(),
                Err(StrategyError::TooLarge {
                    max: MAX_REWARD,
                    ..
                })
            ),
            "{cfg:?}"
        );
    }
    let largest = RewardConfig {
        goal: MAX_REWARD,
        defender_holds_disk: -MAX_REWARD,
        ..RewardConfig::default()
    };
    assert!(largest.validate().is_ok());
}

#[test]
fn the_approach_potential_is_highest_on_the_blocking_point_and_not_a_step_term() {
    let cfg = RewardConfig::default();
    let far = quiet_scene();
    let mut near = far;
    near.blocker = DVec2::new(0.0, 0.8);
    let point = scene_blocking_point(&cfg, &far);
    assert_eq!(
        approach_potential(&cfg, &far),
        -cfg.approach_defender * far.blocker.distance(point)
    );
    assert!(approach_potential(&cfg, &near) > approach_potential(&cfg, &far));
    let mut on_point = far;
    on_point.blocker = point;
    assert_eq!(approach_potential(&cfg, &on_point), 0.0);
    // Shaping is added per transition by the learner (gamma Phi(s') - Phi(s)), never per step here.
    let events = RewardEvents::default();
    assert_eq!(scene_reward(&cfg, &far, &near, &events), 0.0);
    let off = RewardConfig {
        approach_defender: 0.0,
        ..RewardConfig::default()
    };
    assert_eq!(approach_potential(&off, &far), 0.0);
}

#[test]
fn the_blocker_playing_the_disk_is_negative() {
    let cfg = RewardConfig::default();
    let s = quiet_scene();
    let touch = RewardEvents {
        blocker_touched_disk: true,
        ..RewardEvents::default()
    };
    let terms = scene_reward_terms(&cfg, &s, &s, &touch);
    assert_eq!(terms.blocker_touches_disk, cfg.blocker_touches_disk);
    assert!(terms.total() < 0.0);
}
