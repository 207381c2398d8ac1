//! Pictures as SVG (plotters' SVG backend), from solver outputs; no HTTP.

pub mod bloom;
pub mod map;
pub mod regimes;
pub mod trajectory;

/// Picture size: readable at 800 × 600.
pub const SIZE: (u32, u32) = (800, 600);

/// A plotting failure (a bug: the inputs are validated).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("plot failed: {0}")]
pub struct PlotError(pub String);

pub(crate) fn err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError(format!("{e:?}"))
}
