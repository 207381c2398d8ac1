//! Solver tests: reference table, numerical integration, properties.

mod dop853;
mod properties;
mod reference;
mod tolerances;
