//! How the work of a request runs: the bounded solver pool
//! ([`solver_pool`]), the budget of large responses in flight ([`budget`])
//! and the service's readiness ([`readiness`]).

pub mod budget;
pub mod large_response;
pub mod readiness;
pub mod solver_pool;
