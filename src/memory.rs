//! The memory this process may use, and the budget of its requests' working
//! memory derived from it.
//!
//! The limit is the cgroup's the process runs in (v2 `memory.max`, v1
//! `memory.limit_in_bytes`, the tightest up the hierarchy: what the kernel's
//! memcg OOM killer enforces, and what Kubernetes sets from
//! `resources.limits.memory`), read once at start with `sysinfo`. The budget
//! is what is left of it for the requests that reserve their working memory
//! (`http::runtime::budget`) once the process's own resident memory at rest,
//! the connections' share (each of `--max-connections` may hold a request
//! that reserves nothing: at most `UNRESERVED_REQUEST_BYTES` and its body,
//! `--body-limit`) and the allocator's pages between requests are set aside. SECURITY.md ("Memory")
//! has the measurements these constants come from.

/// The most a request that reserves nothing in the memory budget allocates
/// while it is served, besides its body (at most `--body-limit`): a single
/// state's envelope, precession or inverse, the probes, the documents. Such
/// requests are bounded by the connection cap instead: each connection's
/// share is this and the body limit. `tests/memory/` checks every one of
/// them against it.
pub const UNRESERVED_REQUEST_BYTES: u64 = 64 * 1024;

/// Resident memory of the process at rest (binary, runtime, thread stacks
/// touched, the allocator's metadata), with room.
pub const RESIDENT_AT_REST_BYTES: u64 = 32 * 1024 * 1024;

/// The allocator's pages beyond what is allocated, as a share of the
/// budget: freed pages it keeps for reuse, and fragmentation (one part in
/// this many).
pub const ALLOCATOR_SHARE: u64 = 4;

/// The budget when the process runs under no memory limit: the one that
/// fits the Deployment's 256 MiB.
pub const UNLIMITED_BUDGET_BYTES: u64 = 128 * 1024 * 1024;

/// The smallest budget the process starts with: a limit that leaves less is
/// refused at start.
pub const MIN_BUDGET_BYTES: u64 = 16 * 1024 * 1024;

/// The cgroup memory limit of this process, when one is set below the
/// machine's memory.
pub fn cgroup_limit() -> Option<u64> {
    let pid = sysinfo::get_current_pid().ok()?;
    let mut system = sysinfo::System::new().ok()?;
    system.refresh_memory();
    system.refresh_processes_specifics(
        sysinfo::ProcessesToUpdate::Some(&[pid]),
        false,
        sysinfo::ProcessRefreshKind::nothing(),
    );
    let limits = system.process(pid)?.cgroup_limits()?;
    limit_below(limits.total_memory, system.total_memory())
}

/// A cgroup's memory, as sysinfo reports it, is a limit when it is below the
/// machine's (without one, sysinfo reports the machine's).
fn limit_below(cgroup_memory: u64, machine_memory: u64) -> Option<u64> {
    (cgroup_memory < machine_memory).then_some(cgroup_memory)
}

/// The budget for a process limited to `limit` bytes with `max_connections`
/// connections and bodies of at most `body_limit` bytes: the limit less its
/// resident memory at rest and the connections' share, of which the
/// allocator's share is kept back. Without a limit,
/// [`UNLIMITED_BUDGET_BYTES`]. `Err` says why a limit is too small.
pub fn budget(
    limit: Option<u64>,
    max_connections: usize,
    body_limit: usize,
) -> Result<u64, String> {
    let Some(limit) = limit else {
        return Ok(UNLIMITED_BUDGET_BYTES);
    };
    let connections = max_connections as u64 * (UNRESERVED_REQUEST_BYTES + body_limit as u64);
    let left = limit.saturating_sub(RESIDENT_AT_REST_BYTES + connections);
    let budget = left - left / ALLOCATOR_SHARE;
    if budget < MIN_BUDGET_BYTES {
        return Err(format!(
            "the memory limit of {} MiB leaves {} MiB for requests once {} MiB at rest and {} MiB for {max_connections} connections are set aside, less than {} MiB: raise the limit, lower --max-connections, or give --response-budget-bytes",
            limit >> 20,
            budget >> 20,
            RESIDENT_AT_REST_BYTES >> 20,
            connections >> 20,
            MIN_BUDGET_BYTES >> 20
        ));
    }
    Ok(budget)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MIB: u64 = 1024 * 1024;

    #[test]
    fn a_cgroup_below_the_machine_is_a_limit() {
        assert_eq!(limit_below(256 * MIB, 24 * 1024 * MIB), Some(256 * MIB));
        assert_eq!(limit_below(24 * 1024 * MIB, 24 * 1024 * MIB), None);
        assert_eq!(limit_below(u64::MAX, 24 * 1024 * MIB), None);
    }

    /// The budget's terms one at a time: 128 MiB without a limit (the
    /// documented default); 32 MiB at rest; 64 KiB and the body limit a
    /// connection; a quarter for the allocator; at least 16 MiB.
    #[test]
    fn each_term_of_the_budget_counts() {
        assert_eq!(budget(None, 768, 64 * 1024), Ok(128 * MIB));
        // No connections: (limit − 32 MiB) × 3/4.
        assert_eq!(budget(Some(64 * MIB), 0, 0), Ok(24 * MIB));
        // 16 connections of 64 KiB + 0: 1 MiB more set aside.
        assert_eq!(budget(Some(65 * MIB), 16, 0), Ok(24 * MIB));
        // 8 connections of 64 KiB + 64 KiB: 1 MiB.
        assert_eq!(budget(Some(65 * MIB), 8, 64 * 1024), Ok(24 * MIB));
        // Exactly 16 MiB is enough (22 369 621 bytes left, of which a
        // quarter, rounded down, is the allocator's); a byte less is not.
        assert_eq!(budget(Some(32 * MIB + 22_369_621), 0, 0), Ok(16 * MIB));
        assert!(budget(Some(32 * MIB + 22_369_620), 0, 0).is_err());
    }

    #[test]
    fn the_deployments_limit_leaves_its_budget() {
        // 256 MiB less 32 at rest and 512 × (64 + 64) KiB = 64 for
        // connections: 160 MiB, of which a quarter for the allocator.
        assert_eq!(budget(Some(256 * MIB), 512, 64 * 1024), Ok(120 * MIB));
        assert_eq!(budget(None, 512, 64 * 1024), Ok(UNLIMITED_BUDGET_BYTES));
        let refused = budget(Some(64 * MIB), 768, 64 * 1024).expect_err("too small");
        assert!(refused.contains("64 MiB"), "{refused}");
        assert!(budget(Some(64 * MIB), 50, 64 * 1024).is_ok());
    }
}
