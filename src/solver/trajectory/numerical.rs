//! Numerical integration with DOP853 (`ode_solvers`), sampled exactly at the
//! requested times.
//!
//! `ode_solvers` 0.6's `Dense` output is not used: it extrapolates a `t_end`
//! that lies on its grid, and hangs for `t0 < 0`. Instead each interval between
//! consecutive sample times is integrated on its own in `Sparse` mode, starting
//! from the state at the end of the previous one, and the end time of every
//! interval is checked to be the requested time (to rounding).
//!
//! The initial state is the state at `t0` (`0` for every request): the first
//! interval runs from `t0` to the first sample time, so a window of times that
//! starts later is sampled from the same motion. Intervals are cut at the
//! multiples of a chunk length, fixed per system, so that memory (the steps of
//! one interval are held) and the integrator's step limit stay bounded however
//! long the interval, and the cuts do not depend on which samples are asked for.

use nalgebra::SVector;
use ode_solvers::dop_shared::OutputType;
use ode_solvers::{Dop853, System};

/// Relative and absolute tolerance of the numerical method.
pub const DOP853_TOL: f64 = 1e-12;

/// How far (in units of `ε |t1|`) the integrator's last step may end from the
/// requested time: the rounding of `x + (t1 − x)`, with room to spare.
const SEGMENT_END_ULPS: f64 = 4.0;

/// Shortest piece of an interval cut at a chunk boundary, as a fraction of the
/// chunk: the integrator's step would underflow on a sliver.
const MIN_PIECE: f64 = 1e-3;

/// Intervals shorter than this, relative to their end time, are one Euler
/// step (its error `O(Δt²)` is far below the tolerance; DOP853's step size
/// would underflow near `ε |t|`).
const REL_TINY_INTERVAL: f64 = 1e-12;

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

/// Integrate `system` from `y0` at `t0` and return, at every time of `times`
/// (ascending, finite, `≥ t0`), the state and the value of `observe` there.
///
/// `observe(t, y)` is called at `t0` and at every accepted step, in order of
/// time, so it can follow a quantity continuously (an unwrapped phase) however
/// far apart the samples; the value returned for a sample is the one observed
/// at its time. Intervals are cut at the multiples of `chunk` (> 0).
pub fn integrate_sampled<F, O, T, const D: usize>(
    system: &F,
    y0: SVector<f64, D>,
    t0: f64,
    times: &[f64],
    chunk: f64,
    mut observe: O,
) -> Result<Vec<(SVector<f64, D>, T)>, NumericalError>
where
    F: System<f64, SVector<f64, D>> + Clone,
    O: FnMut(f64, &SVector<f64, D>) -> T,
    T: Clone,
{
    let mut out = Vec::with_capacity(times.len());
    let mut y = y0;
    let mut t = t0;
    let mut observed = observe(t0, &y0);
    for &t_next in times {
        while t_next > t {
            // The next multiple of `chunk` after `t`, or the sample time; no
            // piece shorter than `MIN_PIECE · chunk` is cut off either end.
            let mut index = (t / chunk).floor() + 1.0;
            while index * chunk < t + MIN_PIECE * chunk {
                index += 1.0;
            }
            let cut = index * chunk;
            let t_to = if cut < t_next - MIN_PIECE * chunk {
                cut
            } else {
                t_next
            };
            let (y_to, o) = integrate_observed(system, y, t, t_to, &mut observe)?;
            y = y_to;
            observed = o;
            t = t_to;
        }
        out.push((y, observed.clone()));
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
    integrate_observed(system, y0, t0, t1, |_, _| ()).map(|(y, ())| y)
}

/// [`integrate`], calling `observe` at every accepted step; returns the state
/// at `t1` and what `observe` returned there.
fn integrate_observed<F, O, T, const D: usize>(
    system: &F,
    y0: SVector<f64, D>,
    t0: f64,
    t1: f64,
    mut observe: O,
) -> Result<(SVector<f64, D>, T), NumericalError>
where
    F: System<f64, SVector<f64, D>> + Clone,
    O: FnMut(f64, &SVector<f64, D>) -> T,
{
    if t1 - t0 <= REL_TINY_INTERVAL * t1.abs() {
        let mut dy = SVector::<f64, D>::zeros();
        system.system(t0, &y0, &mut dy);
        let y1 = y0 + dy * (t1 - t0);
        let observed = observe(t1, &y1);
        return Ok((y1, observed));
    }
    let mut stepper = Dop853::new(system.clone(), t0, t1, t1 - t0, y0, DOP853_TOL, DOP853_TOL);
    stepper.set_output(OutputType::Sparse);
    stepper.integrate().map_err(|e| NumericalError::Failed {
        t: t0,
        detail: e.to_string(),
    })?;
    let mut last = None;
    for (&x, y) in stepper.x_out().iter().zip(stepper.y_out()).skip(1) {
        last = Some((x, *y, observe(x, y)));
    }
    match last {
        // The last step is `t1 − x`, and `x + (t1 − x)` can round an ulp away
        // from `t1`; the state there is the state at `t1` to far below the
        // method's tolerance.
        Some((t_end, y, observed))
            if (t_end - t1).abs() <= SEGMENT_END_ULPS * f64::EPSILON * t1.abs() =>
        {
            Ok((y, observed))
        }
        other => Err(NumericalError::Failed {
            t: t0,
            detail: format!(
                "the integrator stopped at {:?} instead of {t1}",
                other.map(|(t, _, _)| t)
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::spring::PendulumParams;
    use crate::solver::trajectory::pendulum::FullModel;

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

    /// Samples a hair's breadth from a chunk boundary or from each other must
    /// not leave the integrator a sliver to step over (its step size would
    /// underflow): seen as "step size underflow" at t = 96.29… in a
    /// full-model request before slivers were avoided.
    #[test]
    fn samples_next_to_chunk_boundaries_and_each_other_integrate() {
        let model = FullModel(PendulumParams::new(9.81, 1.0, None).expect("spring"));
        let y0 = SVector::from([0.02, 0.0, 0.01, 0.0, 0.01, 0.0]);
        let chunk = 1.5;
        let boundary = 7.0 * chunk;
        let times = [
            boundary - 3e-14,
            boundary + 2e-14,
            boundary + 2e-14 + 1e-15,
            2.0 * boundary,
        ];
        let sampled = integrate_sampled(&model, y0, 0.0, &times, chunk, |_, _| ())
            .unwrap_or_else(|e| panic!("{e}"));
        let direct = integrate(&model, y0, 0.0, 2.0 * boundary).expect("one interval");
        let last = sampled.last().expect("samples").0;
        assert!(
            (last - direct).amax() < 1e-9,
            "{:e}",
            (last - direct).amax()
        );
        assert!((sampled[0].0 - sampled[2].0).amax() < 1e-12);
    }
}
