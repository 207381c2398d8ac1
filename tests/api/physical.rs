//! The `physical` block of `/envelope` and `/precession`: a state on a real
//! spring, in seconds and metres, checked against the pendulum tests' own
//! numbers (`tests/solver/pendulum.rs`: at `ε = 0.04` on `g = 9.81`, `ℓ = 1`,
//! the state `(1, 0.3, 0.5·h_max)` scaled by `κε` has a pulsation period of
//! 48.0 s and `Δφ = 1.068086` rad), against the bob the trajectory draws, and
//! the pendulum form against the trajectory's reading of the same bob.

use crate::helpers::{assert_error, get, num, post_json};
use axum::http::StatusCode;
use serde_json::{json, Value};
use swinging_spring::solver::h_max;

const G: f64 = 9.81;

/// `κ = 3√g/(4ℓ^{3/2})` of the spring `g = 9.81`, `ℓ = 1`.
fn kappa() -> f64 {
    0.75 * G.sqrt()
}

/// The pendulum tests' state `(1, 0.3, 0.5·h_max)` scaled by `κε`.
fn scaled_state(eps: f64) -> (f64, f64, f64) {
    let s = kappa() * eps;
    (s * s, 0.3 * s * s, 0.5 * h_max(1.0, 0.3) * s * s * s)
}

fn query((n, j, h): (f64, f64, f64)) -> String {
    format!("n={n:e}&j={j:e}&h={h:e}")
}

fn close(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs()
}

#[tokio::test]
async fn the_physical_block_is_the_envelope_in_seconds_and_metres() {
    let state = scaled_state(0.04);
    let bare = get(&format!("/envelope?{}", query(state))).await;
    assert_eq!(bare.status, StatusCode::OK, "{}", bare.json);
    assert!(
        bare.json.get("physical").is_none(),
        "no spring, no block: {}",
        bare.json
    );
    let reply = get(&format!("/envelope?{}&g=9.81&length=1", query(state))).await;
    assert_eq!(reply.status, StatusCode::OK, "{}", reply.json);
    let physical = &reply.json["physical"];
    let period = num(&bare.json, "/pulsation/period");
    let deg = num(&bare.json, "/precession/deg");
    // The pendulum tests' numbers.
    assert!((period - 48.0).abs() < 0.05, "T = {period}");
    assert!((deg.to_radians() - 1.068086).abs() < 1e-6, "Δφ = {deg}°");
    // The spring and the size of the motion.
    assert_eq!(num(physical, "/g"), G);
    assert_eq!(num(physical, "/length"), 1.0);
    assert!(
        close(num(physical, "/omega_r"), G.sqrt(), 1e-15),
        "{physical}"
    );
    assert!(
        close(num(physical, "/omega_z"), 2.0 * G.sqrt(), 1e-15),
        "{physical}"
    );
    assert!(close(num(physical, "/epsilon"), 0.04, 1e-14), "{physical}");
    // The envelope, in seconds and degrees.
    assert_eq!(num(physical, "/pulsation_period"), period);
    assert_eq!(num(physical, "/precession_deg"), deg);
    let rate = num(physical, "/precession_rate_deg");
    assert!(close(rate, deg / period, 1e-15), "{physical}");
    assert!(
        close(num(physical, "/quarter_turn_time"), 90.0 / rate, 1e-15),
        "{physical}"
    );
    // /precession has the same block.
    let precession = get(&format!("/precession?{}&g=9.81&length=1", query(state))).await;
    assert_eq!(precession.status, StatusCode::OK, "{}", precession.json);
    assert_eq!(&precession.json["physical"], physical);
}

/// The largest excursions are those of the bob the three-wave trajectory
/// draws over a pulsation (sampled every 12 ms: the maxima within 2e-3).
#[tokio::test]
async fn the_largest_excursions_are_those_of_the_drawn_bob() {
    let (n, j, h) = scaled_state(0.04);
    let body = json!({
        "state": {"invariants": {"n": n, "j": j, "h": h}},
        "spring": {"g": G, "length": 1.0},
        "periods": 1.0,
        "samples": 4001,
    });
    let trajectory = post_json("/trajectory", &body.to_string()).await;
    assert_eq!(trajectory.status, StatusCode::OK, "{}", trajectory.json);
    let column = |name: &str| -> Vec<f64> {
        trajectory.json["series"][name]
            .as_array()
            .expect("column")
            .iter()
            .map(|v| v.as_f64().expect("number"))
            .collect()
    };
    let (x, y, z) = (column("x"), column("y"), column("z"));
    let horizontal = x
        .iter()
        .zip(&y)
        .map(|(x, y)| x.hypot(*y))
        .fold(0.0, f64::max);
    let vertical = z.iter().map(|z| z.abs()).fold(0.0, f64::max);
    let reply = get(&format!("/envelope?{}&g=9.81&length=1", query((n, j, h)))).await;
    let physical = &reply.json["physical"];
    let (max_h, max_v) = (
        num(physical, "/max_horizontal"),
        num(physical, "/max_vertical"),
    );
    assert!(
        close(horizontal, max_h, 2e-3) && horizontal <= max_h * (1.0 + 1e-12),
        "{horizontal} vs {max_h}"
    );
    assert!(
        close(vertical, max_v, 2e-3) && vertical <= max_v * (1.0 + 1e-12),
        "{vertical} vs {max_v}"
    );
}

/// The energy `ω_R² N/κ²` is the quadratic energy of the oscillation: the
/// bob's (cubic) energy differs from it at first order in `ε`.
#[tokio::test]
async fn the_energy_is_the_envelope_s_to_first_order_in_epsilon() {
    let mut errors = Vec::new();
    for eps in [0.02, 0.01, 0.005] {
        let (n, j, h) = scaled_state(eps);
        let reply = get(&format!("/envelope?{}&g=9.81&length=1", query((n, j, h)))).await;
        let energy = num(&reply.json["physical"], "/energy_per_mass");
        assert!(
            close(energy, G * n / (kappa() * kappa()), 1e-15),
            "{energy}"
        );
        let body = json!({
            "state": {"invariants": {"n": n, "j": j, "h": h}},
            "spring": {"g": G, "length": 1.0},
            "times": [0.0],
        });
        let trajectory = post_json("/trajectory", &body.to_string()).await;
        let bob = num(&trajectory.json, "/series/energy/0");
        let error = (bob - energy).abs() / energy;
        assert!(error < 2.0 * eps, "ε = {eps}: relative {error}");
        errors.push(error);
    }
    for pair in errors.windows(2) {
        assert!(
            (pair[1] / pair[0] - 0.5).abs() < 0.05,
            "first order: {errors:?}"
        );
    }
}

fn bob() -> Value {
    json!({"g": G, "length": 1.0, "x": 0.05, "y": 0.0, "z": 0.03, "vx": 0.0, "vy": 0.1, "vz": 0.0})
}

#[tokio::test]
async fn a_pendulum_state_has_the_invariants_of_its_bob_in_every_form() {
    let post = post_json("/envelope", &json!({"pendulum": bob()}).to_string()).await;
    assert_eq!(post.status, StatusCode::OK, "{}", post.json);
    let read = post_json(
        "/trajectory",
        &json!({"state": {"pendulum": bob()}, "times": [0.0]}).to_string(),
    )
    .await;
    assert_eq!(read.status, StatusCode::OK, "{}", read.json);
    for k in ["n", "j", "h"] {
        assert_eq!(
            post.json["invariants"][k], read.json["invariants"][k],
            "{k}"
        );
    }
    assert!(post.json["physical"].is_object(), "{}", post.json);
    let get_form = get("/envelope?g=9.81&length=1&x=0.05&y=0&z=0.03&vx=0&vy=0.1&vz=0").await;
    assert_eq!(get_form.json, post.json);
    // The invariants with the spring give the same block.
    let inv = &post.json["invariants"];
    let body = json!({"invariants": {"n": inv["n"], "j": inv["j"], "h": inv["h"]}, "spring": {"g": G, "length": 1.0}});
    let with_spring = post_json("/precession", &body.to_string()).await;
    assert_eq!(with_spring.status, StatusCode::OK, "{}", with_spring.json);
    assert_eq!(with_spring.json["physical"], post.json["physical"]);
}

#[tokio::test]
async fn a_spring_is_resonant_given_once_and_of_ordinary_size() {
    let mut detuned = bob();
    detuned["omega_z"] = json!(7.0);
    let cases = [
        (
            post_json("/envelope", &json!({"pendulum": detuned}).to_string()).await,
            StatusCode::UNPROCESSABLE_ENTITY,
            "out_of_range",
            Some("pendulum.omega_z"),
        ),
        (
            post_json(
                "/precession",
                &json!({"pendulum": bob(), "spring": {"g": G, "length": 1.0}}).to_string(),
            )
            .await,
            StatusCode::UNPROCESSABLE_ENTITY,
            "invalid_state",
            Some("spring"),
        ),
        (
            post_json(
                "/envelope",
                &json!({"invariants": {"n": 1, "j": 0.3, "h": 0.05}, "pendulum": bob()}).to_string(),
            )
            .await,
            StatusCode::UNPROCESSABLE_ENTITY,
            "invalid_state",
            None,
        ),
        (
            post_json(
                "/envelope",
                &json!({"invariants": {"n": 1, "j": 0.3, "h": 0.05}, "spring": {"g": -1, "length": 1}}).to_string(),
            )
            .await,
            StatusCode::UNPROCESSABLE_ENTITY,
            "out_of_range",
            Some("spring.g"),
        ),
        (
            get("/envelope?n=1&j=0.3&h=0.05&x=0.05").await,
            StatusCode::UNPROCESSABLE_ENTITY,
            "invalid_state",
            None,
        ),
        (
            get("/envelope?g=9.81&length=1&x=0.05&y=0&z=0.03&vx=0&vy=0.1").await,
            StatusCode::BAD_REQUEST,
            "invalid_query",
            Some("vz"),
        ),
        (
            get("/precession?x=0.05&y=0&z=0.03&vx=0&vy=0.1&vz=0&length=1").await,
            StatusCode::BAD_REQUEST,
            "invalid_query",
            Some("g"),
        ),
        (
            get("/envelope?n=1&j=0.3&h=0.05&g=9.81").await,
            StatusCode::BAD_REQUEST,
            "invalid_query",
            Some("length"),
        ),
        (
            get("/envelope?n=1&j=0.3&h=0.05&g=9.81&length=1&omega_z=7").await,
            StatusCode::UNPROCESSABLE_ENTITY,
            "out_of_range",
            Some("omega_z"),
        ),
        // κ ≈ 4e-198: the energy ω_R²N/κ² of N = 1e100 overflows.
        (
            get("/envelope?n=1e100&j=0&h=0&g=1.4e-45&length=3.5e116").await,
            StatusCode::UNPROCESSABLE_ENTITY,
            "out_of_range",
            Some("length"),
        ),
    ];
    for (reply, status, code, field) in cases {
        assert_error(&reply, status, code, field);
    }
}
