//! How the work of a request runs: the bounded solver pool
//! ([`solver_pool`]) and the budget of large responses in flight
//! ([`budget`]).

pub mod budget;
pub mod solver_pool;
