//! Sparse replacing eligibility traces for Watkins's Q(lambda).

/// Traces below this are dropped: after the decay has brought an entry's trace under 1e-4 its
/// remaining updates are below 1e-4 of the TD error, and dropping it bounds the work per update.
pub const TRACE_CUTOFF: f64 = 1e-4;

/// `(state, action, trace)` of recently visited entries, in first-visit order (deterministic).
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct EligibilityTraces {
    entries: Vec<(usize, usize, f64)>,
}

impl EligibilityTraces {
    /// Replacing traces (Singh & Sutton 1996): the visited entry's trace becomes 1 and the other
    /// actions of the same state are cleared.
    pub(crate) fn replace(&mut self, state: usize, action: usize) {
        self.entries.retain(|&(s, a, _)| s != state || a == action);
        match self
            .entries
            .iter_mut()
            .find(|(s, a, _)| (*s, *a) == (state, action))
        {
            Some(entry) => entry.2 = 1.0,
            None => self.entries.push((state, action, 1.0)),
        }
    }

    /// Multiplies every trace by `factor` and drops those under [`TRACE_CUTOFF`].
    pub(crate) fn decay(&mut self, factor: f64) {
        for entry in &mut self.entries {
            entry.2 *= factor;
        }
        self.entries.retain(|&(_, _, e)| e >= TRACE_CUTOFF);
    }

    pub(crate) fn clear(&mut self) {
        self.entries.clear();
    }

    pub(crate) fn iter(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        self.entries.iter().copied()
    }
}
