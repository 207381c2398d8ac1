//! What the binary says it is: `--version`, the first log line and the
//! `build_info` gauge name the same version, commit and tree.

use crate::support::{binary, Service};
use std::process::Command;

/// `--version`'s `0.1.0 (commit <40 hex>, clean|dirty)`: the commit and the
/// tree's word.
fn version_output() -> (String, String) {
    let output = Command::new(binary())
        .arg("--version")
        .output()
        .expect("run --version");
    assert!(output.status.success(), "{:?}", output.status);
    assert!(output.stderr.is_empty(), "stderr: {:?}", output.stderr);
    let line = String::from_utf8(output.stdout).expect("UTF-8");
    let expected_start = format!("swinging-spring {} (commit ", env!("CARGO_PKG_VERSION"));
    let rest = line
        .strip_prefix(&expected_start)
        .and_then(|rest| rest.strip_suffix(")\n"))
        .unwrap_or_else(|| panic!("--version printed {line:?}"));
    let (commit, tree) = rest
        .split_once(", ")
        .unwrap_or_else(|| panic!("--version printed {line:?}"));
    assert!(
        commit.len() == 40 && commit.bytes().all(|b| b.is_ascii_hexdigit()),
        "not a git commit: {commit:?} (built outside a repository?)"
    );
    assert!(["clean", "dirty"].contains(&tree), "{tree:?}");
    (commit.to_string(), tree.to_string())
}

#[tokio::test]
async fn version_first_log_line_and_build_info_agree() {
    let (commit, tree) = version_output();
    let service = Service::start(&["--log-format", "json"]);
    let first = service.startup_lines.first().expect("a log line");
    let line: serde_json::Value = serde_json::from_str(first).expect("a JSON log line");
    assert_eq!(line["message"], "starting swinging-spring", "{first}");
    assert_eq!(line["version"], env!("CARGO_PKG_VERSION"), "{first}");
    assert_eq!(line["commit"], commit.as_str(), "{first}");
    assert_eq!(line["tree"], tree.as_str(), "{first}");

    let metrics = reqwest::get(format!("{}/metrics", service.base))
        .await
        .expect("GET /metrics")
        .text()
        .await
        .expect("body");
    let dirty = if tree == "dirty" { "true" } else { "false" };
    let gauge = format!(
        "build_info{{version=\"{}\",commit=\"{commit}\",dirty=\"{dirty}\"}} 1",
        env!("CARGO_PKG_VERSION")
    );
    assert!(
        metrics.lines().any(|l| l == gauge),
        "no `{gauge}` in /metrics:\n{metrics}"
    );
}
