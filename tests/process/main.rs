//! Tests of the service as a process: the binary with its real stdout and
//! stderr, signals and sockets. The binary is `$SPRING_BIN` when set (CI
//! points it at `target/release/swinging-spring`), otherwise the one Cargo
//! builds for these tests.

#[path = "../support/batches.rs"]
mod batches;
mod build_info;
mod draining;
mod hostile_bodies;
mod lifecycle;
#[path = "../support/listening.rs"]
mod listening;
mod log_stall;
mod memory;
mod memory_limit;
mod open_files;
mod slow_clients;
mod slow_readers;
mod soak;
mod support;
mod unparsed_heads;
