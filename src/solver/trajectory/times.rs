//! When a trajectory is sampled: explicit times, a uniform window, or a
//! uniform window measured in pulsation periods. Validated when built, so a
//! [`TimeSpec`] always describes at least one finite, non-negative time; only
//! what depends on the state (the period) or on the service's limits is left
//! to [`compute`](super::compute).

use crate::solver::error::{InvalidInput, InvalidKind, SolverError};

/// When to sample. The initial state is the state at `t = 0` whatever the
/// times: a window that starts later samples the same motion.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSpec(Spec);

#[derive(Debug, Clone, PartialEq)]
enum Spec {
    /// Explicit times, `≥ 0`, strictly ascending, at least one.
    Times(Vec<f64>),
    /// `samples` times uniform on `[t_start, t_end]`.
    Uniform {
        t_start: f64,
        t_end: f64,
        samples: u64,
    },
    /// `samples` times uniform on `[t_start, t_start + periods · T]`.
    Periods {
        t_start: f64,
        periods: f64,
        samples: u64,
    },
}

fn invalid(field: &'static str, message: String) -> InvalidInput {
    InvalidInput::new(field, InvalidKind::OutOfRange, message)
}

fn non_negative(field: &'static str, value: f64) -> Result<f64, InvalidInput> {
    let value = InvalidInput::finite(field, value)?;
    if value < 0.0 {
        return Err(invalid(field, format!("{field} = {value} must be ≥ 0")));
    }
    Ok(value)
}

fn at_least_one(samples: u64) -> Result<u64, InvalidInput> {
    if samples == 0 {
        return Err(invalid(
            "samples",
            "0 samples requested: at least 1 is needed".to_string(),
        ));
    }
    Ok(samples)
}

impl TimeSpec {
    /// Explicit sample times.
    ///
    /// # Domain
    /// At least one time; each finite and `≥ 0`; strictly ascending.
    /// Errors name `times`.
    pub fn times(times: Vec<f64>) -> Result<TimeSpec, InvalidInput> {
        if times.is_empty() {
            return Err(invalid(
                "times",
                "no sample times given: at least one is needed".to_string(),
            ));
        }
        let mut previous = -1.0;
        for &t in &times {
            if !t.is_finite() || t < 0.0 {
                return Err(invalid(
                    "times",
                    format!("times must be finite and ≥ 0, got {t}"),
                ));
            }
            if t <= previous {
                return Err(invalid(
                    "times",
                    format!("times must be strictly ascending: {t} follows {previous}"),
                ));
            }
            previous = t;
        }
        Ok(TimeSpec(Spec::Times(times)))
    }

    /// `samples` times uniform on `[t_start, t_end]`, both ends included
    /// (`samples = 1`: `t_start` alone).
    ///
    /// # Domain
    /// `t_start, t_end` finite and `≥ 0`; `samples ≥ 1`; `t_end > t_start`
    /// when `samples > 1` (the samples must also be distinct doubles, checked
    /// when they are made).
    pub fn uniform(t_start: f64, t_end: f64, samples: u64) -> Result<TimeSpec, InvalidInput> {
        let t_start = non_negative("t_start", t_start)?;
        let t_end = non_negative("t_end", t_end)?;
        let samples = at_least_one(samples)?;
        check_window(t_start, t_end, samples, "t_end")?;
        Ok(TimeSpec(Spec::Uniform {
            t_start,
            t_end,
            samples,
        }))
    }

    /// `samples` times uniform over `periods` pulsation periods from the time
    /// `t_start`.
    ///
    /// # Domain
    /// `t_start` finite and `≥ 0`; `periods` finite and `> 0`; `samples ≥ 1`.
    /// The state must have a finite period (checked by
    /// [`compute`](super::compute)).
    pub fn periods(t_start: f64, periods: f64, samples: u64) -> Result<TimeSpec, InvalidInput> {
        let t_start = non_negative("t_start", t_start)?;
        let periods = InvalidInput::finite("periods", periods)?;
        if periods <= 0.0 {
            return Err(invalid(
                "periods",
                format!("periods = {periods} must be > 0"),
            ));
        }
        let samples = at_least_one(samples)?;
        Ok(TimeSpec(Spec::Periods {
            t_start,
            periods,
            samples,
        }))
    }

    /// How many samples are asked for.
    pub fn sample_count(&self) -> u64 {
        match &self.0 {
            Spec::Times(times) => times.len() as u64,
            Spec::Uniform { samples, .. } | Spec::Periods { samples, .. } => *samples,
        }
    }

    /// The input that sets the number of samples, for errors about it:
    /// `times` or `samples`.
    pub fn count_field(&self) -> &'static str {
        match &self.0 {
            Spec::Times(_) => "times",
            Spec::Uniform { .. } | Spec::Periods { .. } => "samples",
        }
    }

    /// The input that sets the end of the sampled span, for errors about it:
    /// `times`, `t_end` or `periods`.
    pub fn span_field(&self) -> &'static str {
        match &self.0 {
            Spec::Times(_) => "times",
            Spec::Uniform { .. } => "t_end",
            Spec::Periods { .. } => "periods",
        }
    }

    /// The sample times for a state of pulsation period `period` (`None`:
    /// infinite, at the homoclinic orbit). Materialises
    /// [`sample_count`](Self::sample_count) times: bound it first.
    pub(crate) fn resolve(&self, period: Option<f64>) -> Result<Vec<f64>, SolverError> {
        match &self.0 {
            Spec::Times(times) => Ok(times.clone()),
            Spec::Uniform {
                t_start,
                t_end,
                samples,
            } => Ok(distinct_uniform_times(*t_start, *t_end, *samples, "t_end")?),
            Spec::Periods {
                t_start,
                periods,
                samples,
            } => {
                let Some(period) = period else {
                    return Err(invalid(
                        "periods",
                        "the period is infinite at the homoclinic point: give the window's end time or explicit times".to_string(),
                    )
                    .into());
                };
                let t_end = t_start + periods * period;
                check_window(*t_start, t_end, *samples, "periods")?;
                Ok(distinct_uniform_times(
                    *t_start, t_end, *samples, "periods",
                )?)
            }
        }
    }
}

/// A window of more than one uniform sample must end at a finite time after
/// its start.
fn check_window(
    t_start: f64,
    t_end: f64,
    samples: u64,
    field: &'static str,
) -> Result<(), InvalidInput> {
    if !t_end.is_finite() {
        return Err(invalid(
            field,
            format!("the window ends at {t_end}: it must end at a finite time"),
        ));
    }
    if samples == 1 {
        return Ok(());
    }
    if t_end <= t_start {
        return Err(invalid(
            field,
            format!("{samples} samples need a window of positive length: the end {t_end} must exceed the start {t_start}"),
        ));
    }
    Ok(())
}

/// The uniform times of a checked window, refused if two of them are the
/// same double (materialised only here, after the caller has bounded
/// `samples`).
fn distinct_uniform_times(
    t_start: f64,
    t_end: f64,
    samples: u64,
    field: &'static str,
) -> Result<Vec<f64>, InvalidInput> {
    let times = uniform_times(t_start, t_end, samples);
    if times.windows(2).any(|w| w[1] <= w[0]) {
        return Err(invalid(
            field,
            format!("{samples} samples on [{t_start}, {t_end}] are closer than the resolution of the times: ask for fewer samples or a wider window"),
        ));
    }
    Ok(times)
}

/// `t_start + (t_end − t_start)·k/(samples − 1)`, the last exactly `t_end`.
fn uniform_times(t_start: f64, t_end: f64, samples: u64) -> Vec<f64> {
    if samples == 1 {
        return vec![t_start];
    }
    let last = (samples - 1) as f64;
    let span = t_end - t_start;
    (0..samples)
        .map(|k| {
            if k == samples - 1 {
                t_end
            } else {
                t_start + span * (k as f64) / last
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_form_is_checked_when_built_naming_its_field() {
        let field = |r: Result<TimeSpec, InvalidInput>| r.expect_err("refused").field;
        assert_eq!(field(TimeSpec::times(vec![])), "times");
        assert_eq!(field(TimeSpec::times(vec![0.0, 2.0, 1.0])), "times");
        assert_eq!(field(TimeSpec::times(vec![-1.0])), "times");
        assert_eq!(field(TimeSpec::uniform(-1.0, 2.0, 3)), "t_start");
        assert_eq!(field(TimeSpec::uniform(0.0, f64::NAN, 3)), "t_end");
        assert_eq!(field(TimeSpec::uniform(2.0, 2.0, 3)), "t_end");
        assert_eq!(field(TimeSpec::uniform(0.0, 1.0, 0)), "samples");
        assert_eq!(field(TimeSpec::periods(0.0, 0.0, 3)), "periods");
        assert_eq!(field(TimeSpec::periods(f64::INFINITY, 1.0, 3)), "t_start");
        assert!(TimeSpec::uniform(2.0, 2.0, 1).is_ok());
    }

    #[test]
    fn a_window_in_periods_needs_a_finite_period() {
        let spec = TimeSpec::periods(1.0, 2.0, 5).expect("valid");
        assert_eq!(
            spec.resolve(Some(0.5)).expect("times"),
            [1.0, 1.25, 1.5, 1.75, 2.0]
        );
        assert!(spec.resolve(None).is_err());
        let crowded = TimeSpec::uniform(1.0, 1.0 + 4.0 * f64::EPSILON, 9).expect("valid");
        assert!(crowded.resolve(None).is_err(), "9 samples in 4 ulps");
    }
}
