//! What the paper's time and bloom figures sample (Figs. Blooms, and the
//! amplitudes against time): the span, the number of samples, and `|A|`,
//! `|B|`, `|C|`, `φ` of the analytic solution from the paper's initial
//! condition. The pictures (`crate::plot`) only draw these.

use super::error::{InvalidInput, InvalidKind, SolverError};
use super::state::Invariants;
use super::trajectory::amplitudes_at_turning_point;
use super::trajectory::analytic::AnalyticThreeWave;
use super::{Alpha, Envelope};
use std::f64::consts::PI;

/// Most pulsation periods of a bloom.
pub const MAX_BLOOM_PERIODS: f64 = 200.0;
/// Most pulsation periods of a time plot.
pub const MAX_TIME_PLOT_PERIODS: f64 = 50.0;
/// Pulsation periods of a time plot when none are asked for.
pub const DEFAULT_TIME_PLOT_PERIODS: f64 = 3.0;
/// Samples of a time plot.
pub const TIME_PLOT_SAMPLES: usize = 2000;
/// Samples per pulsation period of a bloom, and its bounds.
pub const BLOOM_SAMPLES_PER_PERIOD: f64 = 200.0;
pub const BLOOM_SAMPLES: (usize, usize) = (200, 40_000);

/// `|A|, |B|, |C|` and the unwrapped azimuth `φ` at uniform times.
#[derive(Debug, Clone, PartialEq)]
pub struct AmplitudeSamples {
    /// Times, from 0.
    pub t: Vec<f64>,
    /// `|A|`, `|B|`, `|C|` at each time.
    pub abs: [Vec<f64>; 3],
    /// `φ` at each time.
    pub phi: Vec<f64>,
}

impl AmplitudeSamples {
    /// The swing's semi-major axis `|A| + |B|` at each time: the radius the
    /// bloom draws at azimuth `φ`.
    pub fn semi_major(&self) -> Vec<f64> {
        self.abs[0]
            .iter()
            .zip(&self.abs[1])
            .map(|(a, b)| a + b)
            .collect()
    }
}

/// A figure's samples and the envelope they show.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The envelope of the state.
    pub envelope: Envelope,
    /// Pulsation periods drawn.
    pub periods: f64,
    /// The samples.
    pub samples: AmplitudeSamples,
}

/// `periods` checked to lie in `(0, max]` (errors name `periods`).
pub fn periods_within(periods: f64, max: f64) -> Result<f64, InvalidInput> {
    if periods.is_finite() && periods > 0.0 && periods <= max {
        Ok(periods)
    } else {
        Err(InvalidInput::new(
            "periods",
            InvalidKind::OutOfRange,
            format!("periods = {periods} must lie in (0, {max}]"),
        ))
    }
}

/// The amplitudes against time over `periods` pulsation periods (the EP
/// period `2π/ω_P` at the homoclinic orbit), 2000 samples.
pub fn time_plot(inv: &Invariants, periods: f64) -> Result<Figure, SolverError> {
    let periods = periods_within(periods, MAX_TIME_PLOT_PERIODS)?;
    let envelope = Envelope::new(inv, Alpha::default())?;
    let span = periods * envelope.period.unwrap_or(2.0 * PI / envelope.ep_frequency);
    let samples = amplitude_samples(inv, span, TIME_PLOT_SAMPLES)?;
    Ok(Figure {
        envelope,
        periods,
        samples,
    })
}

/// The bloom: by default enough pulsations for about 180° of total
/// precession (the paper's choice, at most 200; two without precession),
/// 200 samples per pulsation within [200, 40 000]. The homoclinic orbit has
/// no pulsation to draw (an error naming `j`).
pub fn bloom(inv: &Invariants, periods: Option<f64>) -> Result<Figure, SolverError> {
    bloom_of(inv, BloomPlan::new(inv, periods)?)
}

/// What a bloom draws, decided before any sample is computed (so that its
/// memory can be known first): the envelope, the pulsations and the number
/// of samples.
#[derive(Debug, Clone)]
pub struct BloomPlan {
    envelope: Envelope,
    period: f64,
    periods: f64,
    /// The samples the bloom will compute.
    pub samples: usize,
}

impl BloomPlan {
    /// The plan of [`bloom`] for `inv` and the `periods` asked (if any).
    pub fn new(inv: &Invariants, periods: Option<f64>) -> Result<Self, SolverError> {
        let requested = periods
            .map(|p| periods_within(p, MAX_BLOOM_PERIODS))
            .transpose()?;
        let envelope = Envelope::new(inv, Alpha::default())?;
        let Some(period) = envelope.period else {
            return Err(InvalidInput::new(
                "j",
                InvalidKind::OutOfRange,
                "the homoclinic orbit has no pulsation to draw".to_string(),
            )
            .into());
        };
        let turn = envelope.precession_rad.abs();
        let periods = requested.unwrap_or(if turn > 0.0 {
            (PI / turn).ceil().min(MAX_BLOOM_PERIODS)
        } else {
            2.0
        });
        let samples =
            ((periods * BLOOM_SAMPLES_PER_PERIOD) as usize).clamp(BLOOM_SAMPLES.0, BLOOM_SAMPLES.1);
        Ok(BloomPlan {
            envelope,
            period,
            periods,
            samples,
        })
    }
}

/// The bloom of `inv` as `plan` (made for `inv`) says.
pub fn bloom_of(inv: &Invariants, plan: BloomPlan) -> Result<Figure, SolverError> {
    let samples = amplitude_samples(inv, plan.periods * plan.period, plan.samples)?;
    Ok(Figure {
        envelope: plan.envelope,
        periods: plan.periods,
        samples,
    })
}

/// `samples` (≥ 2) uniform samples on `[0, t_end]` of the analytic solution
/// from the paper's initial condition.
fn amplitude_samples(
    inv: &Invariants,
    t_end: f64,
    samples: usize,
) -> Result<AmplitudeSamples, SolverError> {
    let solution = AnalyticThreeWave::new(&amplitudes_at_turning_point(inv)?)?;
    let mut t = Vec::with_capacity(samples);
    let mut abs: [Vec<f64>; 3] = Default::default();
    let mut phi = Vec::with_capacity(samples);
    for i in 0..samples {
        let ti = t_end * i as f64 / (samples - 1) as f64;
        let p = solution.at(ti)?;
        t.push(ti);
        abs[0].push(p.a.norm());
        abs[1].push(p.b.norm());
        abs[2].push(p.c.norm());
        phi.push(p.phi);
    }
    Ok(AmplitudeSamples { t, abs, phi })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bloom's samples span its pulsations exactly: from 0 to `periods`
    /// times the pulsation period, the last sample at the end.
    #[test]
    fn a_bloom_spans_its_pulsations() {
        let inv = Invariants::new(1.0, 0.3, 0.05).expect("state");
        for periods in [None, Some(2.0), Some(7.5)] {
            let figure = bloom(&inv, periods).expect("a bloom");
            let period = figure.envelope.period.expect("a pulsation");
            let t = &figure.samples.t;
            assert_eq!(t[0], 0.0);
            let end = figure.periods * period;
            let last = t[t.len() - 1];
            assert!(
                (last - end).abs() <= 4.0 * f64::EPSILON * end,
                "{last} against {end}"
            );
        }
    }
}
