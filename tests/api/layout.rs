//! The HTTP layer's house rules, read from its `use` lines (ARCHITECTURE.md,
//! "Where new code goes"): a route never imports another route, and no
//! module imports through the layer's root (`src/http/mod.rs` only
//! re-exports, for the rest of the crate and for tests).

use std::path::{Path, PathBuf};

const HTTP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/src/http");

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).expect("read_dir") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// The code of a file without its `#[cfg(test)]` module and comments: the
/// lines the rules are about.
fn code_lines(text: &str) -> Vec<&str> {
    text.lines()
        .take_while(|line| !line.trim_start().starts_with("#[cfg(test)]"))
        .filter(|line| !line.trim_start().starts_with("//"))
        .collect()
}

/// The route a file belongs to: `routes/map.rs` → `map`,
/// `routes/trajectory/query.rs` → `trajectory`.
fn route_of(path: &Path) -> Option<String> {
    let relative = path.strip_prefix(Path::new(HTTP).join("routes")).ok()?;
    let first = relative.components().next()?.as_os_str().to_str()?;
    Some(first.trim_end_matches(".rs").to_string())
}

/// The routes a line names as `crate::http::routes::<route>`.
fn routes_named(line: &str) -> Vec<String> {
    let mut named = Vec::new();
    let mut rest = line;
    while let Some(at) = rest.find("crate::http::routes::") {
        rest = &rest[at + "crate::http::routes::".len()..];
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        named.push(name);
    }
    named
}

#[test]
fn a_route_never_imports_another_route() {
    let mut breaches = Vec::new();
    let files = sources(Path::new(HTTP));
    assert!(files.len() > 20, "{} files under {HTTP}", files.len());
    for path in files {
        let Some(route) = route_of(&path) else {
            continue;
        };
        let text = std::fs::read_to_string(&path).expect("read");
        for line in code_lines(&text) {
            for other in routes_named(line) {
                if other != route {
                    breaches.push(format!("{}: {}", path.display(), line.trim()));
                }
            }
        }
    }
    assert!(
        breaches.is_empty(),
        "routes importing routes:\n{}",
        breaches.join("\n")
    );
}

#[test]
fn no_module_imports_through_the_layer_s_root() {
    // What src/http/mod.rs re-exports: the types, and the functions (whose
    // names are also modules: `crate::http::openapi::refusals` is a module
    // path, `crate::http::openapi()` the re-export); and `super::` from a
    // file beside mod.rs.
    let types = ["AppState", "ErrorCode", "Settings"];
    let functions = ["app", "openapi", "openapi_json"];
    let mut breaches = Vec::new();
    for path in sources(Path::new(HTTP)) {
        if path == Path::new(HTTP).join("mod.rs") {
            continue;
        }
        let beside_root = path.parent() == Some(Path::new(HTTP));
        let text = std::fs::read_to_string(&path).expect("read");
        for line in code_lines(&text) {
            let through_root = line.contains("crate::http::{")
                || line.split("crate::http::").skip(1).any(|rest| {
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                        .collect();
                    types.contains(&name.as_str())
                        || (functions.contains(&name.as_str())
                            && !rest[name.len()..].starts_with("::"))
                })
                || (beside_root && line.contains("super::"));
            if through_root {
                breaches.push(format!("{}: {}", path.display(), line.trim()));
            }
        }
    }
    assert!(
        breaches.is_empty(),
        "imports through src/http/mod.rs:\n{}",
        breaches.join("\n")
    );
}

#[test]
fn the_rules_see_a_breach() {
    assert_eq!(
        routes_named("use crate::http::routes::envelope::X;"),
        ["envelope"]
    );
    let path = Path::new(HTTP).join("routes/trajectory/query.rs");
    assert_eq!(route_of(&path).as_deref(), Some("trajectory"));
    assert_eq!(
        code_lines("use a;\n// use b;\n#[cfg(test)]\nmod tests { use c; }"),
        ["use a;"]
    );
}
