//! Local search on noisy scenarios with an incumbent that accumulates evidence: [`Intensifier`].

use rand::RngExt;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError, check_range};
use crate::gaussian::standard_normal;
use crate::parameter_box::{BoundaryRule, ParameterBox};
use crate::policy_search::PairedGain;

/// How an [`Intensifier`] proposes its next challenger.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Proposal {
    /// Uniformly from the whole box: random search, with the incumbent's intensification.
    Uniform,
    /// The incumbent with one group of `group_size` consecutive coordinates (the group drawn
    /// uniformly; the box's dimension must be a multiple of `group_size`) moved by independent
    /// Gaussian steps of standard deviation `step_fraction` times the box's width, reflected into the
    /// box: a randomised block-coordinate local search.
    Local {
        /// Coordinates moved together, at least 1.
        group_size: usize,
        /// Standard deviation of a step as a fraction of the box's width per coordinate, in (0, 1].
        step_fraction: f64,
    },
}

/// The settings of an [`Intensifier`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IntensifyConfig {
    /// Scenarios a challenger plays at its first look, at least 2; every later look doubles them.
    pub first_look: usize,
    /// New scenarios the incumbent plays before each challenger while it has played fewer than
    /// `max_scenarios` (it plays at least `first_look` before the first one).
    pub incumbent_growth: usize,
    /// The incumbent's scenarios stop growing here: the most a challenger ever plays, at least
    /// `first_look`.
    pub max_scenarios: usize,
    /// Standard errors by which a challenger's paired gain over the incumbent, on every scenario the
    /// incumbent has played, must be positive for it to become the incumbent, `>= 0`.
    pub z: f64,
    /// How challengers are proposed.
    pub proposal: Proposal,
    /// Seed of the proposal stream.
    pub seed: u64,
}

impl Default for IntensifyConfig {
    /// Looks of 16, 32, ... scenarios up to 512, the incumbent growing by 8 per challenger, `z = 1`,
    /// local steps of a quarter of the box in one coordinate at a time.
    fn default() -> Self {
        Self {
            first_look: 16,
            incumbent_growth: 8,
            max_scenarios: 512,
            z: 1.0,
            proposal: Proposal::Local {
                group_size: 1,
                step_fraction: Self::DEFAULT_STEP_FRACTION,
            },
            seed: 0,
        }
    }
}

impl IntensifyConfig {
    /// The default local step: a quarter of the box's width per coordinate.
    pub const DEFAULT_STEP_FRACTION: f64 = 0.25;

    /// Checks every field.
    ///
    /// # Errors
    /// [`RlError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<()> {
        if self.first_look < 2 {
            return Err(RlError::InvalidParameter {
                name: "first_look",
                value: self.first_look as f64,
                reason: "at least 2 scenarios (a paired spread needs two)",
            });
        }
        if self.max_scenarios < self.first_look {
            return Err(RlError::InvalidParameter {
                name: "max_scenarios",
                value: self.max_scenarios as f64,
                reason: "at least first_look",
            });
        }
        check_range("z", self.z, 0.0, f64::MAX, "finite and >= 0")?;
        if let Proposal::Local {
            group_size,
            step_fraction,
        } = self.proposal
        {
            if group_size == 0 {
                return Err(RlError::InvalidParameter {
                    name: "group_size",
                    value: 0.0,
                    reason: "at least 1",
                });
            }
            if !(step_fraction.is_finite() && step_fraction > 0.0 && step_fraction <= 1.0) {
                return Err(RlError::InvalidParameter {
                    name: "step_fraction",
                    value: step_fraction,
                    reason: "in (0, 1]",
                });
            }
        }
        Ok(())
    }
}

/// Who plays the scenarios of a [`Request`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Player {
    /// The incumbent, on new scenarios that extend its record.
    Incumbent,
    /// The current challenger, on scenarios the incumbent has already played.
    Challenger,
}

/// What an [`Intensifier`] wants evaluated next: `point` on the scenarios `first..end` (indices
/// into the caller's fixed stream of scenarios; every point plays scenario `k` identically).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Request {
    /// Who plays.
    pub player: Player,
    /// The parameters to play.
    pub point: Vec<f64>,
    /// First scenario index.
    pub first: usize,
    /// One past the last scenario index.
    pub end: usize,
}

/// What a [`Intensifier::tell`] decided.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Verdict {
    /// The incumbent's record grew.
    IncumbentGrew,
    /// The challenger is not behind on what it played, and differs somewhere: it plays again, twice
    /// as many scenarios.
    Continues,
    /// The challenger is out: behind at a look, level on every scenario, or not shown better on the
    /// full record.
    Rejected,
    /// The challenger is the new incumbent: its paired gain, over the incumbent's whole record.
    Accepted(PairedGain),
}

/// Local search for the best point of a box under noisy evaluation, one challenger at a time
/// against an incumbent whose record of scenarios grows.
///
/// This is the intensification of algorithm configurators (Hutter, Hoos, Leyton-Brown and Stützle,
/// "ParamILS", JAIR 2009, FocusedILS; Hutter, Hoos and Leyton-Brown, "Sequential model-based
/// optimization for general algorithm configuration", LION 2011, the `intensify` procedure): the
/// incumbent plays more and more scenarios (up to [`IntensifyConfig::max_scenarios`]); a challenger
/// plays the incumbent's scenarios, the same ones (common random numbers), in looks of doubling size,
/// and is out as soon as its paired gain over the incumbent is negative, or when it has scored
/// exactly what the incumbent scored on every scenario so far (no evidence either way: usually a step
/// that changed nothing that happened); it replaces the incumbent
/// only when, on the incumbent's whole record, its gain exceeds [`IntensifyConfig::z`] standard
/// errors. Most challengers of a local search are worse or equal and go out cheaply; the incumbent's
/// record, which every acceptance is tested against, keeps the luck of one short evaluation (the
/// winner's curse of keeping the best single score) from deciding what is kept.
///
/// The driver asks ([`Intensifier::ask`]) for a [`Request`], plays it and tells the scores
/// ([`Intensifier::tell`]), one per scenario, higher better. Everything is a function of the seed
/// and the scores told.
#[derive(Debug, Clone)]
pub struct Intensifier {
    bounds: ParameterBox,
    config: IntensifyConfig,
    rng: Xoshiro256PlusPlus,
    incumbent: Vec<f64>,
    incumbent_scores: Vec<f64>,
    challenger: Option<(Vec<f64>, Vec<f64>)>,
    pending: Option<Request>,
    /// Whether the incumbent's record grows before the next challenger (once per challenger judged).
    grow_next: bool,
    challengers: u64,
    accepted: u64,
}

impl Intensifier {
    /// A search in `bounds` from `start` (the first incumbent).
    ///
    /// # Errors
    /// [`IntensifyConfig::validate`]'s errors, [`ParameterBox::check_point`]'s for `start`,
    /// [`RlError::InvalidParameter`] for a start outside the box or a group size that does not
    /// divide the dimension.
    pub fn new(bounds: ParameterBox, start: Vec<f64>, config: IntensifyConfig) -> Result<Self> {
        config.validate()?;
        bounds.check_start(&start)?;
        if let Proposal::Local { group_size, .. } = config.proposal
            && !bounds.dimensions().is_multiple_of(group_size)
        {
            return Err(RlError::InvalidParameter {
                name: "group_size",
                value: group_size as f64,
                reason: "must divide the box's dimension",
            });
        }
        Ok(Self {
            rng: Xoshiro256PlusPlus::seed_from_u64(config.seed),
            bounds,
            config,
            incumbent: start,
            incumbent_scores: Vec::new(),
            challenger: None,
            pending: None,
            grow_next: false,
            challengers: 0,
            accepted: 0,
        })
    }

    /// The settings.
    pub fn config(&self) -> &IntensifyConfig {
        &self.config
    }

    /// The incumbent: the point this search would return now.
    pub fn incumbent(&self) -> &[f64] {
        &self.incumbent
    }

    /// The incumbent's scores, scenario `k` at index `k`.
    pub fn incumbent_scores(&self) -> &[f64] {
        &self.incumbent_scores
    }

    /// Challengers proposed so far.
    pub fn challengers(&self) -> u64 {
        self.challengers
    }

    /// Challengers that became the incumbent.
    pub fn accepted(&self) -> u64 {
        self.accepted
    }

    /// The next evaluation wanted. Asking again before telling returns the same request.
    pub fn ask(&mut self) -> Request {
        if let Some(request) = &self.pending {
            return request.clone();
        }
        let request = match &self.challenger {
            Some((point, played)) => self.challenger_request(point.clone(), played.len()),
            None => match self.incumbent_growth() {
                Some(end) => Request {
                    player: Player::Incumbent,
                    point: self.incumbent.clone(),
                    first: self.incumbent_scores.len(),
                    end,
                },
                None => {
                    let point = self.propose();
                    self.challengers += 1;
                    self.challenger = Some((point.clone(), Vec::new()));
                    self.challenger_request(point, 0)
                }
            },
        };
        self.pending = Some(request.clone());
        request
    }

    /// The scores of the last request, one per scenario in its order.
    ///
    /// # Errors
    /// [`RlError::NothingAsked`] before an ask, [`RlError::LengthMismatch`] for the wrong number of
    /// scores, [`RlError::InvalidParameter`] for a non-finite score; the search is then unchanged.
    pub fn tell(&mut self, scores: &[f64]) -> Result<Verdict> {
        let request = self.pending.as_ref().ok_or(RlError::NothingAsked)?;
        let expected = request.end - request.first;
        if scores.len() != expected {
            return Err(RlError::LengthMismatch {
                what: "scores",
                expected,
                found: scores.len(),
            });
        }
        if let Some(&bad) = scores.iter().find(|s| !s.is_finite()) {
            return Err(RlError::InvalidParameter {
                name: "score",
                value: bad,
                reason: "must be finite",
            });
        }
        let player = request.player;
        self.pending = None;
        match player {
            Player::Incumbent => {
                self.incumbent_scores.extend_from_slice(scores);
                self.grow_next = false;
                Ok(Verdict::IncumbentGrew)
            }
            Player::Challenger => self.judge(scores),
        }
    }

    /// Where the incumbent's record should grow to before the next challenger, if it should: to
    /// the first look's size at the start, then by the growth once per challenger judged.
    fn incumbent_growth(&self) -> Option<usize> {
        let have = self.incumbent_scores.len();
        let want = if have < self.config.first_look {
            self.config.first_look
        } else if self.grow_next {
            have + self.config.incumbent_growth
        } else {
            return None;
        };
        let want = want.min(self.config.max_scenarios);
        (want > have).then_some(want)
    }

    fn challenger_request(&self, point: Vec<f64>, played: usize) -> Request {
        let record = self.incumbent_scores.len();
        let end = if played == 0 {
            self.config.first_look.min(record)
        } else {
            (2 * played).min(record)
        };
        Request {
            player: Player::Challenger,
            point,
            first: played,
            end,
        }
    }

    fn judge(&mut self, scores: &[f64]) -> Result<Verdict> {
        let Some((point, mut played)) = self.challenger.take() else {
            return Err(RlError::NothingAsked);
        };
        played.extend_from_slice(scores);
        let n = played.len();
        let gain = PairedGain::new(&self.incumbent_scores[..n], &played)?;
        let complete = n == self.incumbent_scores.len();
        let verdict = if complete && gain.exceeds(self.config.z) {
            Verdict::Accepted(gain)
        } else if !complete && gain.mean >= 0.0 && !all_level(&self.incumbent_scores[..n], &played)
        {
            Verdict::Continues
        } else {
            Verdict::Rejected
        };
        match verdict {
            Verdict::Accepted(_) => {
                self.incumbent = point;
                self.incumbent_scores = played;
                self.accepted += 1;
                self.grow_next = true;
            }
            Verdict::Continues => self.challenger = Some((point, played)),
            _ => self.grow_next = true,
        }
        Ok(verdict)
    }

    fn propose(&mut self) -> Vec<f64> {
        match self.config.proposal {
            Proposal::Uniform => self.bounds.sample_uniform(&mut self.rng),
            Proposal::Local {
                group_size,
                step_fraction,
            } => {
                let groups = self.bounds.dimensions() / group_size;
                let group = self.rng.random_range(0..groups);
                let mut point = self.incumbent.clone();
                let range = group * group_size..(group + 1) * group_size;
                for i in range {
                    let width = self.bounds.hi()[i] - self.bounds.lo()[i];
                    point[i] += step_fraction * width * standard_normal(&mut self.rng);
                }
                self.bounds.bring_inside(BoundaryRule::Reflect, &mut point);
                point
            }
        }
    }
}

/// True when the challenger scored exactly what the incumbent scored on every scenario: no evidence
/// either way, which on shared scenarios usually means it played the same (a local step that changed
/// nothing that happened), and a full record would only confirm it.
fn all_level(incumbent: &[f64], challenger: &[f64]) -> bool {
    incumbent.iter().zip(challenger).all(|(a, b)| a == b)
}
