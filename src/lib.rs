//! # swinging-spring
//!
//! The reference service for the resonant swinging spring (the elastic
//! pendulum at 2:1 resonance): given initial conditions, the envelope
//! (pulsation and precession) that follows, computed exactly from the
//! three-wave equations' invariants after Lynch & Houghton.
//!
//! Layers, each using only those below it: [`elliptic`] (special functions),
//! [`solver`] (the paper's mathematics), [`http`] (routes, DTOs, errors,
//! OpenAPI), and [`config`] / [`telemetry`] / [`startup`] (the process).

pub mod build_info;
pub mod config;
pub mod elliptic;
pub mod healthcheck;
pub mod http;
pub mod memory;
pub mod plot;
pub mod solver;
pub mod startup;
pub mod telemetry;
