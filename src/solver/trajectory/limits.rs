//! Limits on the work of one trajectory request, and its predicted cost:
//! a request is admitted, or refused before any work, here.

use super::{Method, Model};
use crate::solver::error::{InvalidInput, InvalidKind};

/// Limits on the work of one request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Most samples per request.
    pub max_samples: u64,
    /// Longest three-wave time span, in pulsation periods (the EP period
    /// `2π/ω_P` stands in at the homoclinic point).
    pub max_pulsation_periods: f64,
    /// Longest span of the cubic and full models, in pendular periods `2π/ω_R`.
    pub max_pendular_periods: f64,
    /// Time a request may take, in seconds: requests whose predicted cost
    /// ([`predicted_seconds`]) exceeds it are refused before any work.
    pub time_budget_s: f64,
}

impl Limits {
    /// The service's default limits (its flags' defaults): 100 000 samples,
    /// 10 000 pulsation periods, 100 000 pendular periods, 10 s.
    pub const DEFAULT: Limits = Limits {
        max_samples: 100_000,
        max_pulsation_periods: 10_000.0,
        max_pendular_periods: 100_000.0,
        time_budget_s: 10.0,
    };
}

impl Default for Limits {
    fn default() -> Self {
        Limits::DEFAULT
    }
}

/// Conservative cost per unit of work, in seconds, twice what
/// `cargo bench --bench trajectory` measured on the 2-core development VM
/// (see BENCHMARKS.md): per sample (analytic solution and output), per
/// pulsation period of DOP853 on the three-wave equations, per pendular
/// period of DOP853 on the cubic and full models.
const COST_PER_SAMPLE_S: f64 = 2.0e-6;
const COST_PER_PULSATION_PERIOD_S: f64 = 25e-6;
const COST_PER_PENDULAR_PERIOD_S: f64 = 40e-6;

/// Predicted run time of a request: samples, plus integration span for the
/// numerical methods.
pub fn predicted_seconds(samples: usize, method: Method, model: Model, span_periods: f64) -> f64 {
    let integration = match (model, method) {
        (Model::ThreeWave, Method::Analytic) => 0.0,
        (Model::ThreeWave, Method::Numerical) => span_periods * COST_PER_PULSATION_PERIOD_S,
        (Model::Cubic | Model::Full, _) => span_periods * COST_PER_PENDULAR_PERIOD_S,
    };
    samples as f64 * COST_PER_SAMPLE_S + integration
}

/// Check the number of samples against `limits`, before they are made;
/// `field` names the input that set it (`times` or `samples`).
pub(crate) fn admit_samples(
    limits: &Limits,
    samples: u64,
    field: &'static str,
) -> Result<(), InvalidInput> {
    if samples > limits.max_samples {
        return Err(InvalidInput::new(
            field,
            InvalidKind::OutOfRange,
            format!(
                "{samples} samples requested: between 1 and {} are allowed",
                limits.max_samples
            ),
        ));
    }
    Ok(())
}

/// Check a request of `samples` samples up to time `t_end` against `limits`,
/// `period` being the model's unit of span (the pulsation period for the
/// three-wave model, the pendular period `2π/ω_R` otherwise). `span_field`
/// names the input that set the span (`times`, `t_end` or `periods`).
pub(crate) fn admit(
    limits: &Limits,
    (model, method): (Model, Method),
    samples: usize,
    (t_end, period): (f64, f64),
    span_field: &'static str,
) -> Result<(), InvalidInput> {
    let refuse = |field, message| Err(InvalidInput::new(field, InvalidKind::OutOfRange, message));
    let (max_periods, unit) = match model {
        Model::ThreeWave => (limits.max_pulsation_periods, "pulsation periods (period"),
        Model::Cubic | Model::Full => (limits.max_pendular_periods, "pendular periods (2π/ω_R ="),
    };
    if t_end > max_periods * period {
        return refuse(
            span_field,
            format!("the time span {t_end} exceeds the limit of {max_periods} {unit} {period})"),
        );
    }
    let predicted = predicted_seconds(samples, method, model, t_end / period);
    if predicted > limits.time_budget_s {
        return refuse(
            span_field,
            format!(
                "this request is predicted to take about {predicted:.1} s, over the request time limit of {} s: ask for fewer samples or a shorter span",
                limits.time_budget_s
            ),
        );
    }
    Ok(())
}
