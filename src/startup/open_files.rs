//! The limit of open files (`RLIMIT_NOFILE`): at start the soft limit is
//! raised to the hard one, then compared with the descriptors
//! `--max-connections` needs. Each connection holds one; past the limit
//! `accept` fails, and a client is neither served nor refused with a 503.
//! The soft limit is often 1 024 where the hard one is far higher (systemd,
//! most container runtimes), so raising it is usually enough.

use super::{PROBE_SLOTS, REFUSAL_SLOTS};

/// Descriptors the process holds besides connections: the listener, stdio,
/// the runtime's epoll and event descriptors, and files it may open.
pub const OWN_FILES: u64 = 64;

/// Descriptors needed with `max_connections` connections open: those, the
/// connections being placed or refused past them ([`REFUSAL_SLOTS`]), the
/// probe places ([`PROBE_SLOTS`]) and [`OWN_FILES`].
pub fn needed(max_connections: usize) -> u64 {
    max_connections as u64 + REFUSAL_SLOTS as u64 + PROBE_SLOTS as u64 + OWN_FILES
}

/// Whether `limit` (`None`: unlimited) leaves fewer descriptors than `needed`.
pub fn too_low(limit: Option<u64>, needed: u64) -> bool {
    limit.is_some_and(|limit| limit < needed)
}

/// The soft limit of open files before and after [`raise`] (`None`:
/// unlimited), and why it could not be raised, if it could not.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Raised {
    /// The soft limit the process started with.
    pub before: Option<u64>,
    /// The soft limit now.
    pub after: Option<u64>,
    /// Why `setrlimit` refused the hard limit.
    pub failure: Option<String>,
}

/// Raise the soft limit of open files to the hard limit.
#[cfg(unix)]
pub fn raise() -> Raised {
    use rustix::process::{getrlimit, setrlimit, Resource, Rlimit};
    let limits = getrlimit(Resource::Nofile);
    if limits.current == limits.maximum {
        return Raised {
            before: limits.current,
            after: limits.current,
            failure: None,
        };
    }
    let raised = Rlimit {
        current: limits.maximum,
        maximum: limits.maximum,
    };
    match setrlimit(Resource::Nofile, raised) {
        Ok(()) => Raised {
            before: limits.current,
            after: getrlimit(Resource::Nofile).current,
            failure: None,
        },
        Err(e) => Raised {
            before: limits.current,
            after: limits.current,
            failure: Some(e.to_string()),
        },
    }
}

/// Elsewhere the limit is left as it is and not known.
#[cfg(not(unix))]
pub fn raise() -> Raised {
    Raised {
        before: None,
        after: None,
        failure: None,
    }
}

/// At start: [`raise`] the limit, log what changed, warn when it stays below
/// what `max_connections` [`needed`], and report both in `/metrics`
/// (`open_files_limit`, `open_files_limit_too_low`).
pub fn prepare(max_connections: usize) -> Raised {
    let raised = raise();
    let needed = needed(max_connections);
    let shown =
        |limit: Option<u64>| limit.map_or_else(|| "unlimited".to_owned(), |l| l.to_string());
    if let Some(failure) = &raised.failure {
        tracing::warn!(limit = %shown(raised.before), error = %failure, "cannot raise the open-file limit to its hard limit");
    } else if raised.after != raised.before {
        tracing::info!(from = %shown(raised.before), to = %shown(raised.after), "raised the open-file limit to its hard limit");
    }
    let low = too_low(raised.after, needed);
    if low {
        tracing::warn!(
            limit = %shown(raised.after),
            needed,
            max_connections,
            "the open-file limit is below what --max-connections needs: past it, connections are neither served nor refused; raise the hard limit (ulimit -Hn) or lower --max-connections"
        );
    }
    crate::http::middleware::metrics::init();
    metrics::describe_gauge!(
        "open_files_limit",
        "The process's limit of open files (RLIMIT_NOFILE), after raising it to the hard limit at start (absent: unlimited)"
    );
    metrics::describe_gauge!(
        "open_files_limit_too_low",
        "1 if the limit of open files is below what --max-connections needs (connections + refusals + 64), 0 otherwise"
    );
    if let Some(limit) = raised.after {
        metrics::gauge!("open_files_limit").set(limit as f64);
    }
    metrics::gauge!("open_files_limit_too_low").set(if low { 1.0 } else { 0.0 });
    raised
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_connections_fit_the_common_limit() {
        let needed = needed(super::super::ConnectionLimits::DEFAULT.max_connections);
        assert!(!too_low(Some(1024), needed), "{needed} descriptors needed");
    }

    #[test]
    fn connections_refusals_probe_places_and_own_files_all_count() {
        assert_eq!(
            needed(1000),
            1000 + REFUSAL_SLOTS as u64 + PROBE_SLOTS as u64 + OWN_FILES
        );
        assert!(too_low(Some(needed(1000) - 1), needed(1000)));
        assert!(!too_low(Some(needed(1000)), needed(1000)));
        assert!(!too_low(None, u64::MAX));
    }

    /// In this test process: afterwards the soft limit is the hard one
    /// (or it could not be raised, and that is said).
    #[cfg(unix)]
    #[test]
    fn raising_reaches_the_hard_limit() {
        let raised = raise();
        let now = rustix::process::getrlimit(rustix::process::Resource::Nofile);
        assert_eq!(raised.after, now.current);
        if raised.failure.is_none() {
            assert_eq!(now.current, now.maximum);
        }
    }
}
