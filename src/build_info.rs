//! What the binary was built from: the crate's version, the git commit and
//! whether the tree had uncommitted changes (`build.rs` asks git).
//! `--version` prints it, the first log line and `/metrics`' `build_info`
//! gauge carry it.

use std::sync::LazyLock;

/// The crate's version (`Cargo.toml`).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The git commit the binary was built from (40 hex digits), or `unknown`
/// (built without a repository and without `SPRING_GIT_COMMIT`).
pub fn commit() -> &'static str {
    match env!("SPRING_GIT_COMMIT") {
        "" => "unknown",
        sha => sha,
    }
}

/// Whether the tree had uncommitted changes when the binary's sources were
/// last built: `Some(true)`, `Some(false)`, or `None` if git could not tell.
pub fn dirty() -> Option<bool> {
    match env!("SPRING_GIT_DIRTY") {
        "true" => Some(true),
        "false" => Some(false),
        _ => None,
    }
}

/// [`dirty`] as a word: `dirty`, `clean` or `unknown`.
pub fn tree() -> &'static str {
    match dirty() {
        Some(true) => "dirty",
        Some(false) => "clean",
        None => "unknown",
    }
}

/// What `--version` prints after the program's name:
/// `0.1.0 (commit 1a2b…, clean)`.
pub fn version_line() -> &'static str {
    static LINE: LazyLock<String> =
        LazyLock::new(|| format!("{VERSION} (commit {}, {})", commit(), tree()));
    LINE.as_str()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Built from this repository, the commit is git's full hash and the
    /// line names it.
    #[test]
    fn the_version_line_names_the_version_the_commit_and_the_tree() {
        let commit = commit();
        assert!(
            commit == "unknown"
                || (commit.len() == 40 && commit.bytes().all(|b| b.is_ascii_hexdigit())),
            "{commit}"
        );
        assert_eq!(
            version_line(),
            format!("{VERSION} (commit {commit}, {})", tree())
        );
    }
}
