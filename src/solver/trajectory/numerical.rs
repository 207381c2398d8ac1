//! Numerical integration with DOP853 (`ode_solvers`), sampled exactly at the
//! requested times.
//!
//! `ode_solvers` 0.6's `Dense` output is not used: it extrapolates a `t_end`
//! that lies on its grid, and hangs for `t0 < 0`. Instead each interval between
//! consecutive sample times is integrated on its own in `Sparse` mode, starting
//! from the state at the end of the previous one, and the end time of every
//! interval is checked to be the requested time (to rounding).

use nalgebra::SVector;
use ode_solvers::dop_shared::{IntegrationError, OutputType};
use ode_solvers::{Dop853, System};

/// Relative and absolute tolerance of the numerical method.
pub const DOP853_TOL: f64 = 1e-12;

/// How far (in units of `ε |t1|`) the integrator's last step may end from the
/// requested time: the rounding of `x + (t1 − x)`, with room to spare.
const SEGMENT_END_ULPS: f64 = 4.0;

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
        // The last step is `t1 − x`, and `x + (t1 − x)` can round an ulp away
        // from `t1`; the state there is the state at `t1` to far below the
        // method's tolerance.
        (Some(&t_end), Some(y))
            if (t_end - t1).abs() <= SEGMENT_END_ULPS * f64::EPSILON * t1.abs() =>
        {
            Ok(*y)
        }
        (t_end, _) => Err(NumericalError::Failed {
            t: t0,
            detail: format!("the integrator stopped at {t_end:?} instead of {t1}"),
        }),
    }
}

fn describe(e: &IntegrationError) -> String {
    e.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::trajectory::pendulum::{FullModel, PendulumParams};

    /// `ode_solvers` may end a segment an ulp away from the requested time
    /// (`x + (x_end − x)` need not round to `x_end` when the last step starts
    /// before the midpoint): seen in full-model requests, the first segment
    /// ending at 0.0501930629905047 for 0.050193062990504696. That must not
    /// fail a request.
    #[test]
    fn segments_ending_within_rounding_of_the_sample_time_are_accepted() {
        let model = FullModel(PendulumParams::new(9.81, 1.0, None).expect("spring"));
        let y0 = SVector::from([0.0903807, 0.0, 0.0757306, 0.0, 0.224444, 0.0]);
        let mut ended_off_grid = 0;
        for k in 0..200u32 {
            let t1 = 0.050193062990504696 * (1.0 + f64::from(k) * 1e-3);
            let mut stepper = Dop853::new(model, 0.0, t1, t1, y0, DOP853_TOL, DOP853_TOL);
            stepper.set_output(OutputType::Sparse);
            stepper.integrate().expect("integrates");
            let reached = *stepper.x_out().last().expect("a step");
            if reached != t1 {
                ended_off_grid += 1;
            }
            let y = integrate(&model, y0, 0.0, t1).unwrap_or_else(|e| panic!("t1 = {t1}: {e}"));
            let last = stepper.y_out().last().expect("a state");
            assert!(
                (y - last).amax() == 0.0,
                "t1 = {t1}: not the integrator's state"
            );
        }
        assert!(
            ended_off_grid > 0,
            "no segment ended off the grid: the test tests nothing"
        );
    }
}
