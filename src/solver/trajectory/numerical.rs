//! Numerical integration with DOP853 (`ode_solvers`), sampled exactly at the
//! requested times.
//!
//! `ode_solvers` 0.6's `Dense` output is not used: it extrapolates a `t_end`
//! that lies on its grid, and hangs for `t0 < 0`. Instead each interval between
//! consecutive sample times is integrated on its own in `Sparse` mode, starting
//! from the state at the end of the previous one, and the end time of every
//! interval is checked to be the requested time.

use nalgebra::SVector;
use ode_solvers::dop_shared::{IntegrationError, OutputType};
use ode_solvers::{Dop853, System};

/// Relative and absolute tolerance of the numerical method.
pub const DOP853_TOL: f64 = 1e-12;

/// Why a numerical integration failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NumericalError {
    /// DOP853 gave up (too many steps, or the step size underflowed).
    #[error("numerical integration failed at t = {t}: {detail}")]
    Failed {
        /// Where.
        t: f64,
        /// The integrator's message.
        detail: String,
    },
}

/// Integrate `system` from `y0` at `times[0]` and return the state at every
/// time of `times` (ascending, finite).
pub fn integrate_sampled<F, const D: usize>(
    system: &F,
    y0: SVector<f64, D>,
    times: &[f64],
) -> Result<Vec<SVector<f64, D>>, NumericalError>
where
    F: System<f64, SVector<f64, D>> + Clone,
{
    let mut out = Vec::with_capacity(times.len());
    let Some(&t_first) = times.first() else {
        return Ok(out);
    };
    let mut y = y0;
    let mut t = t_first;
    out.push(y);
    for &t_next in &times[1..] {
        if t_next > t {
            y = integrate(system, y, t, t_next)?;
            t = t_next;
        }
        out.push(y);
    }
    Ok(out)
}

/// Integrate from `t0` to `t1 > t0` and return the state at `t1`.
pub fn integrate<F, const D: usize>(
    system: &F,
    y0: SVector<f64, D>,
    t0: f64,
    t1: f64,
) -> Result<SVector<f64, D>, NumericalError>
where
    F: System<f64, SVector<f64, D>> + Clone,
{
    let mut stepper = Dop853::new(system.clone(), t0, t1, t1 - t0, y0, DOP853_TOL, DOP853_TOL);
    stepper.set_output(OutputType::Sparse);
    stepper.integrate().map_err(|e| NumericalError::Failed {
        t: t0,
        detail: describe(&e),
    })?;
    match (stepper.x_out().last(), stepper.y_out().last()) {
        (Some(&t_end), Some(y)) if t_end == t1 => Ok(*y),
        (t_end, _) => Err(NumericalError::Failed {
            t: t0,
            detail: format!("the integrator stopped at {t_end:?} instead of {t1}"),
        }),
    }
}

fn describe(e: &IntegrationError) -> String {
    e.to_string()
}
