//! No silent garbage: over random valid inputs, every endpoint's 200 response
//! serialises no NaN or infinity (serde_json would write them as `null`, so
//! every `null` must be one the API documents), and reports the invariants it
//! was given.

use crate::helpers::{get, post_json};
use axum::http::StatusCode;
use proptest::prelude::*;
use serde_json::Value;
use swinging_spring::solver::h_max;

/// Keys whose value may be `null`, each for a documented reason: `period` and
/// `k_complete` at the homoclinic point, a method's `rad`/`deg`/`error_deg`
/// where it is undefined (with a `note`), the EP error at `h = 0` on a map,
/// the bob's columns of a trajectory without a bob; the physical block's
/// `pulsation_period` at the homoclinic point and `quarter_turn_time` where the
/// swing plane does not turn.
const NULLABLE: [&str; 15] = [
    "period",
    "pulsation_period",
    "quarter_turn_time",
    "k_complete",
    "rad",
    "deg",
    "error_deg",
    "error_deg_elliptic_parabolic",
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "energy",
];

fn scan(value: &Value, key: &str, path: &str, out: &mut Vec<String>) {
    match value {
        Value::Null if !(NULLABLE.contains(&key) || key == "lz") => {
            out.push(format!("null at {path}"));
        }
        Value::Number(x) if !x.as_f64().is_some_and(f64::is_finite) => {
            out.push(format!("non-finite number at {path}"));
        }
        Value::Object(map) => {
            let undefined = map.get("rad").is_some_and(Value::is_null);
            let explained = map
                .get("note")
                .and_then(Value::as_str)
                .is_some_and(|n| !n.is_empty());
            if undefined && !explained {
                out.push(format!("undefined method without a note at {path}"));
            }
            for (k, v) in map {
                scan(v, k, &format!("{path}.{k}"), out);
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                scan(v, key, &format!("{path}[{i}]"), out);
            }
        }
        _ => {}
    }
}

fn assert_clean(body: &Value, what: &str) -> Result<(), TestCaseError> {
    let mut problems = Vec::new();
    scan(body, "", "", &mut problems);
    prop_assert!(problems.is_empty(), "{what}: {problems:?}");
    Ok(())
}

fn assert_invariants(
    body: &Value,
    n: f64,
    j: f64,
    h: f64,
    what: &str,
) -> Result<(), TestCaseError> {
    for (name, given) in [("n", n), ("j", j), ("h", h)] {
        let got = body["invariants"][name].as_f64();
        prop_assert_eq!(
            got,
            Some(given),
            "{}: invariants.{} reported {:?}, given {}",
            what,
            name,
            got,
            given
        );
    }
    Ok(())
}

/// A valid state: `n` log-uniform over 1e-6…1e6, `j/n`, `h/h_max` anywhere
/// in `[−1, 1]` with the edges and zero often.
fn state() -> impl Strategy<Value = (f64, f64, f64)> {
    let fraction = prop_oneof![
        3 => -1.0..=1.0f64,
        1 => prop_oneof![Just(0.0), Just(1.0), Just(-1.0), Just(1e-12), Just(-1e-12)],
    ];
    (-6.0..=6.0f64, fraction.clone(), fraction).prop_map(|(e, u, v)| {
        let n = 10f64.powf(e);
        let j = n * u;
        (n, j, v * h_max(n, j))
    })
}

fn run<F: std::future::Future<Output = Result<(), TestCaseError>>>(
    f: F,
) -> Result<(), TestCaseError> {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime")
        .block_on(f)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn envelope_and_precession_are_clean((n, j, h) in state()) {
        run(async move {
            for path in ["/envelope", "/precession"] {
                for spring in ["", "&g=9.81&length=1"] {
                    let reply = get(&format!("{path}?n={n:?}&j={j:?}&h={h:?}{spring}")).await;
                    prop_assert_eq!(reply.status, StatusCode::OK, "{} {}", path, reply.json);
                    assert_clean(&reply.json, path)?;
                    assert_invariants(&reply.json, n, j, h, path)?;
                    prop_assert_eq!(reply.json["physical"].is_object(), !spring.is_empty(), "{}", reply.json);
                }
            }
            Ok(())
        })?;
    }

    #[test]
    fn trajectories_are_clean((n, j, h) in state(), model in prop_oneof![Just("three_wave"), Just("full")]) {
        prop_assume!(!(j == 0.0 && h == 0.0)); // the homoclinic orbit has no period to sample by
        run(async move {
            let body = format!(
                r#"{{"state": {{"invariants": {{"n": {n:?}, "j": {j:?}, "h": {h:?}}}}}, "spring": {{"g": 9.81, "length": 1}}, "model": "{model}", "periods": 1, "samples": 64}}"#
            );
            let reply = post_json("/trajectory", &body).await;
            if reply.status == StatusCode::UNPROCESSABLE_ENTITY {
                // Refused up front (a full-model request predicted too costly for
                // a huge n): a clean 422, not garbage.
                prop_assert!(reply.json["error"]["code"].is_string(), "{}", reply.json);
                return Ok(());
            }
            prop_assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
            assert_clean(&reply.json, "/trajectory")?;
            if model == "three_wave" {
                let rel = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300) + 1e-300;
                let got = &reply.json["invariants"];
                prop_assert!(rel(got["n"].as_f64().unwrap_or(f64::NAN), n), "n {}", got);
            }
            Ok(())
        })?;
    }

    #[test]
    fn inverse_is_clean(p in 0.0..=0.999f64, deg in -89.0..=89.0f64, n in prop_oneof![Just(1.0), Just(0.01), Just(1e4)]) {
        run(async move {
            let reply = post_json("/inverse", &format!(r#"{{"n": {n:?}, "p": {p:?}, "precession_deg": {deg:?}}}"#)).await;
            if reply.status == StatusCode::OK {
                assert_clean(&reply.json, "/inverse")?;
            } else {
                prop_assert_eq!(reply.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", reply.json);
                prop_assert!(reply.json["error"]["message"].is_string());
            }
            Ok(())
        })?;
    }

    #[test]
    fn maps_are_clean(nj in 2u64..=12, nh in 2u64..=12, e in -3.0..=3.0f64, alpha in 0.0..=1.0f64) {
        run(async move {
            let n = 10f64.powf(e);
            let reply = get(&format!("/map?n={n:?}&nj={nj}&nh={nh}&alpha={alpha:?}")).await;
            prop_assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
            assert_clean(&reply.json, "/map")?;
            Ok(())
        })?;
    }
}

/// JSON bodies are read with correct rounding: a double sent is the double
/// used (serde_json's default fast parser was an ulp off for some inputs).
#[tokio::test]
async fn json_numbers_are_read_exactly() {
    for n in [
        3.1645010899754346e-6,
        0.1,
        2.2250738585072014e-10,
        9.007199254740993e15,
    ] {
        let reply = post_json(
            "/envelope",
            &format!(r#"{{"invariants": {{"n": {n:?}, "j": 0, "h": 0}}}}"#),
        )
        .await;
        assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
        assert_eq!(
            reply.json["invariants"]["n"].as_f64(),
            Some(n),
            "{}",
            reply.json
        );
    }
}
