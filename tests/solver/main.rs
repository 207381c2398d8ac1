//! Solver tests: reference table, numerical integration, properties.

mod approximations;
mod batch;
mod dop853;
mod exact_forms;
mod figures;
mod inverse;
mod lanes;
mod map;
mod pendulum;
mod properties;
mod reference;
mod regime;
#[path = "../support/table.rs"]
mod table;
mod tolerances;
mod trajectory;
mod trajectory_limits;
