//! What the main job's first line says about the policy it plays: which learner made it, and a
//! hand-listed candidate of the selection called *selected*, never learned.

use strategies::blocker::{Policy, shipped_policy};

#[test]
fn the_shipped_policy_is_reported_as_selected_not_learned() {
    let shipped = shipped_policy().unwrap();
    assert_eq!(
        shipped.departures(),
        0,
        "the shipped rules are FORWARD everywhere"
    );
    let origin = shipped.made_by();
    assert!(origin.starts_with("selected, not learned"), "{origin}");
    assert!(origin.contains("pushes beyond 0.8 m"), "{origin}");
    assert!(
        origin.contains("blocks 0.1 m toward the disk's side"),
        "{origin}"
    );
}

#[test]
fn forward_rules_without_a_candidate_are_the_interceptor() {
    let interceptor: Policy = shipped_policy().unwrap().forward_everywhere();
    let origin = interceptor.made_by();
    assert!(origin.starts_with("the hand-coded interceptor"), "{origin}");
    assert!(!origin.contains("learned:"), "{origin}");
}
