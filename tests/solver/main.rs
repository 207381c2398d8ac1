//! Solver tests: reference table, numerical integration, properties.

mod reference;
mod tolerances;
