//! Results of policies already played, so the selection and the study play each distinct policy once.

use strategies::blocker::Policy;

/// Results of policies already played on one list of seeds, found by policy equality. A trial is a
/// pure function of the policy, the game and the seed, so a stored result is the one playing the
/// policy again would give: the policy selection and the multi-seed study play each distinct policy
/// once.
#[derive(Clone, Debug)]
pub(crate) struct PlayedPolicies<T> {
    seeds: Vec<u64>,
    played: Vec<(Policy, T)>,
}

impl<T> Default for PlayedPolicies<T> {
    fn default() -> Self {
        Self {
            seeds: Vec::new(),
            played: Vec::new(),
        }
    }
}

impl<T> PlayedPolicies<T> {
    /// Keeps the stored results only if they were played on `seeds`; otherwise starts over for them.
    pub(crate) fn keep_for(&mut self, seeds: impl IntoIterator<Item = u64>) {
        let seeds: Vec<u64> = seeds.into_iter().collect();
        if seeds != self.seeds {
            self.seeds = seeds;
            self.played.clear();
        }
    }

    /// The stored result of `policy`.
    pub(crate) fn get(&self, policy: &Policy) -> Option<&T> {
        self.played
            .iter()
            .find(|(p, _)| p == policy)
            .map(|(_, result)| result)
    }

    /// Stores the result of `policy` on the current seeds.
    pub(crate) fn insert(&mut self, policy: Policy, result: T) {
        self.played.push((policy, result));
    }
}
