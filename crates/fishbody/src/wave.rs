//! The travelling body wave (paper, eq. 1) and its discretisation into rows (eq. 2).

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use crate::error::{FishbodyError, finite, in_range, positive};

/// Lighthill's carangiform travelling wave `y(x, t) = (c1 x + c2 x^2) sin(k x - w t)`.
///
/// `x` (m) is measured along the body axis from the first joint toward the tail and `y` (m) is the
/// lateral displacement, positive to the fish's left. The minus sign makes the crests travel from head
/// to tail at the wave speed `w / k`, the direction that pushes water backwards and the fish forwards
/// (the opposite sign gives negative thrust). `k = 2 pi / wavelength`, `w = 2 pi frequency`.
///
/// Many methods take a *phase* in cycles instead of a time: phase `p` is the curve at `t = p / f`,
/// which keeps the shape defined when the frequency is zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyWave {
    /// Linear coefficient of the amplitude envelope (dimensionless). Default 0.1.
    pub c1: f64,
    /// Quadratic coefficient of the amplitude envelope (1/m). Default 0.6 1/m.
    pub c2: f64,
    /// Body wavelength lambda (m). Default 0.4 m, about the body length.
    pub wavelength: f64,
    /// Tail-beat frequency f (Hz). Default 2 Hz, f_max of Table I.
    pub frequency: f64,
}

impl Default for BodyWave {
    /// The wave of the shared reference test vector: c1 = 0.1, c2 = 0.6 1/m, lambda = 0.4 m, f = 2 Hz.
    /// On the Table I tail it gives a 36.8 mm tail amplitude (about 0.09 body lengths, within the
    /// 0.08-0.1 L of swimming carangiform fish) and joint amplitudes of 8-23 degrees that grow toward the tail.
    fn default() -> Self {
        Self {
            c1: 0.1,
            c2: 0.6,
            wavelength: 0.4,
            frequency: 2.0,
        }
    }
}

impl BodyWave {
    /// A validated wave.
    ///
    /// # Errors
    /// [`FishbodyError::NonFinite`] for a non-finite parameter or one so extreme that the wave number
    /// `2 pi / wavelength`, the angular frequency `2 pi f` or the wave speed overflows,
    /// [`FishbodyError::NonPositive`] for a wavelength `<= 0`, [`FishbodyError::OutOfRange`] for a
    /// negative frequency.
    pub fn new(c1: f64, c2: f64, wavelength: f64, frequency: f64) -> Result<Self, FishbodyError> {
        let wave = Self {
            c1,
            c2,
            wavelength,
            frequency,
        };
        wave.validate()?;
        Ok(wave)
    }

    /// A validated wave from the wave number `k` (rad/m) instead of the wavelength.
    ///
    /// # Errors
    /// As [`BodyWave::new`]; a non-positive `k` is [`FishbodyError::NonPositive`].
    pub fn from_wave_number(
        c1: f64,
        c2: f64,
        k: f64,
        frequency: f64,
    ) -> Result<Self, FishbodyError> {
        positive("wave number", k)?;
        Self::new(c1, c2, TAU / k, frequency)
    }

    /// Checks every field (see [`BodyWave::new`]).
    ///
    /// # Errors
    /// As [`BodyWave::new`].
    pub fn validate(&self) -> Result<(), FishbodyError> {
        finite("c1", self.c1)?;
        finite("c2", self.c2)?;
        positive("wavelength", self.wavelength)?;
        in_range("frequency", self.frequency, 0.0, f64::INFINITY)?;
        // A subnormal wavelength or a frequency near f64::MAX passes the checks above, but the curve
        // would then be NaN everywhere.
        finite("wave number", self.k())?;
        finite("angular frequency", self.omega())?;
        finite("wave speed", self.wave_speed())?;
        Ok(())
    }

    /// The same wave at another frequency (Hz).
    ///
    /// # Errors
    /// As [`BodyWave::new`].
    pub fn with_frequency(&self, frequency: f64) -> Result<Self, FishbodyError> {
        Self::new(self.c1, self.c2, self.wavelength, frequency)
    }

    /// Wave number `k = 2 pi / lambda` (rad/m).
    pub fn k(&self) -> f64 {
        TAU / self.wavelength
    }

    /// Angular frequency `w = 2 pi f` (rad/s).
    pub fn omega(&self) -> f64 {
        TAU * self.frequency
    }

    /// Speed at which the crests travel toward the tail, `w / k = lambda f` (m/s).
    pub fn wave_speed(&self) -> f64 {
        self.wavelength * self.frequency
    }

    /// Amplitude envelope `A(x) = c1 x + c2 x^2` (m).
    pub fn amplitude(&self, x: f64) -> f64 {
        (self.c1 + self.c2 * x) * x
    }

    /// Slope of the envelope `A'(x) = c1 + 2 c2 x` (dimensionless).
    pub fn amplitude_slope(&self, x: f64) -> f64 {
        self.c1 + 2.0 * self.c2 * x
    }

    /// Lateral displacement `y(x, t)` (m) at `x` (m) and time `t` (s).
    pub fn y(&self, x: f64, t: f64) -> f64 {
        self.y_at_phase(x, self.frequency * t)
    }

    /// Lateral velocity `dy/dt(x, t) = -w A(x) cos(k x - w t)` (m/s).
    pub fn dy_dt(&self, x: f64, t: f64) -> f64 {
        self.dy_dt_at_phase(x, self.frequency * t)
    }

    /// Body slope `dy/dx(x, t) = A'(x) sin(k x - w t) + k A(x) cos(k x - w t)` (dimensionless).
    pub fn dy_dx(&self, x: f64, t: f64) -> f64 {
        self.dy_dx_at_phase(x, self.frequency * t)
    }

    /// Lateral displacement (m) at `x` (m) and `phase` (cycles): `A(x) sin(k x - 2 pi phase)`.
    pub fn y_at_phase(&self, x: f64, phase: f64) -> f64 {
        self.amplitude(x) * (self.k() * x - TAU * phase).sin()
    }

    /// Lateral velocity (m/s) at `x` (m) and `phase` (cycles).
    pub fn dy_dt_at_phase(&self, x: f64, phase: f64) -> f64 {
        -self.omega() * self.amplitude(x) * (self.k() * x - TAU * phase).cos()
    }

    /// Body slope (dimensionless) at `x` (m) and `phase` (cycles).
    pub fn dy_dx_at_phase(&self, x: f64, phase: f64) -> f64 {
        let (sin, cos) = (self.k() * x - TAU * phase).sin_cos();
        self.amplitude_slope(x) * sin + self.k() * self.amplitude(x) * cos
    }

    /// Row `i` of the `rows`-row discretisation of one period (paper, eq. 2):
    /// `y(x, i) = A(x) sin(k x - 2 pi i / M)` (m). Row `i` is the curve at phase `i / M`.
    ///
    /// # Errors
    /// [`FishbodyError::TooFewRows`] if `rows < 2`.
    pub fn row_y(&self, x: f64, row: usize, rows: usize) -> Result<f64, FishbodyError> {
        Ok(self.y_at_phase(x, row_phase(row, rows)?))
    }

    /// Lighthill's elongated-body mean thrust (N) of the tail at `x = tail_x` (m), for a fin of span
    /// `fin_span` (m) in water of density `water_density` (kg/m^3) swimming at `forward_speed` (m/s):
    ///
    /// `T = (m_v / 4) [A_L^2 w^2 - U^2 (A'_L^2 + A_L^2 k^2)]`, `m_v = (pi / 4) rho s^2`,
    ///
    /// the closed-form period average of `(m_v / 2) [(dh/dt)^2 - U^2 (dh/dx)^2]`
    /// (see [`BodyWave::mean_thrust_sampled`]). Positive at rest, it falls with `U^2` and vanishes at
    /// [`BodyWave::zero_thrust_speed`], a little below the wave speed. Non-finite input gives `NaN`.
    pub fn mean_thrust(
        &self,
        tail_x: f64,
        fin_span: f64,
        water_density: f64,
        forward_speed: f64,
    ) -> f64 {
        let added_mass = added_mass_per_length(fin_span, water_density);
        let a = self.amplitude(tail_x);
        let slope = self.amplitude_slope(tail_x);
        let k = self.k();
        let w = self.omega();
        let u2 = forward_speed * forward_speed;
        0.25 * added_mass * (a * a * w * w - u2 * (slope * slope + a * a * k * k))
    }

    /// The same mean thrust (N) as [`BodyWave::mean_thrust`], averaged numerically over `samples` equally
    /// spaced phases of one period from the sampled tail velocity and slope
    /// ([`BodyWave::tail_period`]). Equal to the closed form up to rounding for `samples >= 3`.
    /// `samples == 0` gives `NaN`.
    pub fn mean_thrust_sampled(
        &self,
        tail_x: f64,
        fin_span: f64,
        water_density: f64,
        forward_speed: f64,
        samples: usize,
    ) -> f64 {
        let added_mass = added_mass_per_length(fin_span, water_density);
        let u2 = forward_speed * forward_speed;
        let sum = self.sum_over_period(tail_x, samples, |s| {
            s.velocity * s.velocity - u2 * s.slope * s.slope
        });
        0.5 * added_mass * sum / samples as f64
    }

    /// Lighthill's mean rate of working (W) of the tail at `x = tail_x` (m) on the water:
    /// `P = m_v U <w dh/dt>` with `w = dh/dt + U dh/dx` the lateral velocity of the water at the tail,
    /// which for this wave is `P = (m_v / 2) U A_L^2 w (w - U k)`.
    ///
    /// Unlike the mean thrust (built from squares), the power sees the travelling direction: a wave
    /// running head to tail works on the water (`P > 0`) while slower than its wave speed, and the
    /// power lost in the wake, `P - T U = (m_v / 2) U <w^2>`, shrinks as `U` approaches the wave speed
    /// (down to the part the growing envelope leaves, `(m_v / 4) U^3 A'_L^2` at `U = w / k`).
    /// Averaged numerically over `samples` phases (exact for `samples >= 3`); `samples == 0` gives `NaN`.
    pub fn mean_power(
        &self,
        tail_x: f64,
        fin_span: f64,
        water_density: f64,
        forward_speed: f64,
        samples: usize,
    ) -> f64 {
        let added_mass = added_mass_per_length(fin_span, water_density);
        let sum = self.sum_over_period(tail_x, samples, |s| {
            (s.velocity + forward_speed * s.slope) * s.velocity
        });
        added_mass * forward_speed * sum / samples as f64
    }

    /// Forward speed (m/s) at which the mean thrust vanishes:
    /// `U0 = w A_L / sqrt(A'_L^2 + A_L^2 k^2)`. It is below the wave speed `w / k` whenever the envelope
    /// grows (`A'_L != 0`): the growing amplitude steepens the tail, which costs thrust. Zero if the tail
    /// does not move.
    pub fn zero_thrust_speed(&self, tail_x: f64) -> f64 {
        let a = self.amplitude(tail_x);
        let slope = self.amplitude_slope(tail_x);
        let steepness = (slope * slope + a * a * self.k() * self.k()).sqrt();
        if steepness > 0.0 {
            self.omega() * a.abs() / steepness
        } else {
            0.0
        }
    }

    /// Kinematics of the body point `x = tail_x` (m), usually the tail tip, at `phase` (cycles).
    pub fn tail_sample(&self, tail_x: f64, phase: f64) -> TailSample {
        let time = if self.frequency > 0.0 {
            phase / self.frequency
        } else {
            0.0
        };
        TailSample {
            phase,
            time,
            displacement: self.y_at_phase(tail_x, phase),
            velocity: self.dy_dt_at_phase(tail_x, phase),
            slope: self.dy_dx_at_phase(tail_x, phase),
        }
    }

    /// `samples` equally spaced [`TailSample`]s over one period, phases `0, 1/n, ..., (n-1)/n`.
    pub fn tail_period(&self, tail_x: f64, samples: usize) -> Vec<TailSample> {
        self.period_samples(tail_x, samples).collect()
    }

    /// The tail at `samples` equally spaced phases `i / samples` of one period.
    fn period_samples(&self, tail_x: f64, samples: usize) -> impl Iterator<Item = TailSample> + '_ {
        (0..samples).map(move |i| self.tail_sample(tail_x, i as f64 / samples as f64))
    }

    /// `sum_i f(tail sample at phase i / samples)`: the period averages divide it by `samples` themselves.
    fn sum_over_period(&self, tail_x: f64, samples: usize, f: impl Fn(TailSample) -> f64) -> f64 {
        self.period_samples(tail_x, samples).map(f).sum()
    }
}

/// Kinematics of one body point, typically the tail tip, at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TailSample {
    /// Phase within the period (cycles).
    pub phase: f64,
    /// Time since phase 0 (s); 0 when the frequency is 0.
    pub time: f64,
    /// Lateral displacement `h` (m), positive to the fish's left.
    pub displacement: f64,
    /// Lateral velocity `dh/dt` (m/s).
    pub velocity: f64,
    /// Body slope `dh/dx` (dimensionless).
    pub slope: f64,
}

/// Phase (cycles) of row `row` of a `rows`-row period: `row / rows` (a row beyond the period lies
/// in a later one).
///
/// # Errors
/// [`FishbodyError::TooFewRows`] if `rows < 2`: a period needs at least two rows (and zero rows would
/// give a non-finite phase).
pub fn row_phase(row: usize, rows: usize) -> Result<f64, FishbodyError> {
    if rows < 2 {
        return Err(FishbodyError::TooFewRows { rows });
    }
    Ok(row as f64 / rows as f64)
}

/// Lighthill's added mass per unit length at the fin, `m_v = (pi / 4) rho s^2` (kg/m).
pub fn added_mass_per_length(fin_span: f64, water_density: f64) -> f64 {
    0.25 * PI * water_density * fin_span * fin_span
}
