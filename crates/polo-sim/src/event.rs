//! Events reported by a control step.

use serde::{Deserialize, Serialize};

/// A part of a fish that can touch something.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Segment {
    /// The rigid head and fore-body (the nose is its front end).
    Head,
    /// Tail link `0..3`, front to tail.
    Link(u8),
}

impl Segment {
    /// Index 0 for the head, `1 + i` for link `i`.
    pub fn index(self) -> usize {
        match self {
            Segment::Head => 0,
            Segment::Link(i) => 1 + i as usize,
        }
    }

    /// The world's four collision segments, in index order: the head, then tail links 0, 1, 2.
    pub const ALL: [Segment; 4] = [
        Segment::Head,
        Segment::Link(0),
        Segment::Link(1),
        Segment::Link(2),
    ];

    /// Inverse of [`Segment::index`]; `None` beyond `Link(255)` (index 256), which no `Segment`
    /// has.
    pub fn from_index(index: usize) -> Option<Segment> {
        match index {
            0 => Some(Segment::Head),
            _ => u8::try_from(index - 1).ok().map(Segment::Link),
        }
    }
}

/// Something that happened during a control step. Each event is reported at most once per step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Event {
    /// A segment of `fish` was in contact with the disk.
    DiskTouch {
        /// Fish index (0 attacker, 1 blocker, 2 defender).
        fish: usize,
        /// The touching segment.
        segment: Segment,
    },
    /// Fish `a` and fish `b` (`a < b`) were in contact.
    FishContact {
        /// Lower fish index.
        a: usize,
        /// Higher fish index.
        b: usize,
    },
    /// The disk struck a gate post.
    DiskHitPost,
    /// The disk struck a wall (tank or pocket).
    DiskHitWall,
    /// The disk lies entirely inside the pocket: the offence scores and the trial terminates.
    Goal,
}

/// Allocation-free accumulator of the events of one control step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct EventFlags {
    /// Bit `segment` of `disk_touch[fish]`.
    pub disk_touch: [u8; 3],
    /// Bits 0 (0-1), 1 (0-2), 2 (1-2).
    pub fish_contact: u8,
    pub hit_post: bool,
    pub hit_wall: bool,
    pub goal: bool,
}

impl EventFlags {
    /// Bit of the fish pair `(a, b)`, `a < b`.
    pub fn pair_bit(a: usize, b: usize) -> u8 {
        match (a, b) {
            (0, 1) => 1,
            (0, 2) => 2,
            _ => 4,
        }
    }

    /// The events in a fixed order: touches by fish and segment, fish contacts, post, wall, goal.
    pub fn to_events(self) -> Vec<Event> {
        let mut events = Vec::new();
        for (fish, bits) in self.disk_touch.iter().enumerate() {
            for segment in Segment::ALL {
                if bits & (1 << segment.index()) != 0 {
                    events.push(Event::DiskTouch { fish, segment });
                }
            }
        }
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            if self.fish_contact & Self::pair_bit(a, b) != 0 {
                events.push(Event::FishContact { a, b });
            }
        }
        if self.hit_post {
            events.push(Event::DiskHitPost);
        }
        if self.hit_wall {
            events.push(Event::DiskHitWall);
        }
        if self.goal {
            events.push(Event::Goal);
        }
        events
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_indices_round_trip_and_stop_at_the_last_link() {
        for (i, segment) in Segment::ALL.into_iter().enumerate() {
            assert_eq!(segment.index(), i);
            assert_eq!(Segment::from_index(i), Some(segment));
        }
        assert_eq!(Segment::from_index(256), Some(Segment::Link(255)));
        assert_eq!(Segment::from_index(257), None);
        assert_eq!(Segment::from_index(usize::MAX), None);
    }
}
