//! Build information for `--version`, the `build_info` gauge and the first
//! log line (`src/build_info.rs`): the git commit (`SPRING_GIT_COMMIT`) and
//! whether the tree had uncommitted changes (`SPRING_GIT_DIRTY`: `true`,
//! `false`, or empty if git could not tell).
//!
//! Hand-written, two `git` calls: vergen-gitcl, the crate for this, needs
//! rustc 1.96 from its version 10 on, and its 1.x line builds nine crates
//! (two versions of vergen-lib among them) for the same two calls.
//!
//! Without a repository (a container build copies no `.git`), the values
//! come from the environment variables of the same names (the Dockerfile's
//! build arguments); with neither, the binary says `unknown`.

use std::process::Command;

/// `git args…` in the crate's directory: its trimmed stdout, if it succeeded.
fn git(args: &[&str]) -> Option<String> {
    let output = Command::new("git").args(args).output().ok()?;
    output
        .status
        .success()
        .then(|| String::from_utf8_lossy(&output.stdout).trim().to_string())
}

fn main() {
    let from_env = |name: &str| std::env::var(name).ok().filter(|v| !v.is_empty());
    let commit = from_env("SPRING_GIT_COMMIT")
        .or_else(|| git(&["rev-parse", "HEAD"]))
        .unwrap_or_default();
    let dirty = from_env("SPRING_GIT_DIRTY")
        .or_else(|| {
            git(&[
                "--no-optional-locks",
                "status",
                "--porcelain",
                "--untracked-files=no",
            ])
            .map(|changes| (!changes.is_empty()).to_string())
        })
        .unwrap_or_default();
    println!("cargo:rustc-env=SPRING_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=SPRING_GIT_DIRTY={dirty}");
    // Again when HEAD moves or the index changes (a commit, a checkout, an
    // add), and when the binary's own inputs change, so that an edit after
    // the last commit shows as dirty.
    if let Some(git_dir) = git(&["rev-parse", "--git-dir"]) {
        for file in ["HEAD", "index"] {
            println!("cargo:rerun-if-changed={git_dir}/{file}");
        }
        if let Some(head_ref) = git(&["symbolic-ref", "-q", "HEAD"]) {
            println!("cargo:rerun-if-changed={git_dir}/{head_ref}");
        }
    }
    for input in ["build.rs", "src", "Cargo.toml", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={input}");
    }
    println!("cargo:rerun-if-env-changed=SPRING_GIT_COMMIT");
    println!("cargo:rerun-if-env-changed=SPRING_GIT_DIRTY");
}
