//! Calls every operation of the service through the client progenitor
//! generates from `openapi/openapi-3.0.json` (build.rs), with real inputs,
//! and checks each answer: one line per call, exit 1 on any failure.
//!
//!     swinging-spring-rust-client http://127.0.0.1:8080
//!
//! The Arrow IPC bodies of `POST /envelopes` and `GET /map` are not in the
//! 3.0 rendering (JSON only); tests/clients/python/arrow_batch.py checks them.

mod generated {
    // progenitor's code as it writes it: a specific error status after the
    // `4XX` range it sorts first is unreachable, and harmless (same body).
    #![allow(unreachable_patterns, clippy::all)]
    include!(concat!(env!("OUT_DIR"), "/client.rs"));
}

use futures::TryStreamExt;
use generated::types::{self, ErrorCode};
use generated::{ByteStream, Client, Error, ResponseValue};
use std::process::ExitCode;

/// The outcome of one call: what was seen, or what is wrong.
type Outcome = Result<String, String>;

/// The calls made and the failures among them.
#[derive(Default)]
struct Report {
    calls: usize,
    failed: usize,
}

impl Report {
    fn record(&mut self, operation: &str, what: &str, outcome: Outcome) {
        self.calls += 1;
        match outcome {
            Ok(seen) => println!("ok    {operation:<22} {what}: {seen}"),
            Err(wrong) => {
                self.failed += 1;
                println!("FAIL  {operation:<22} {what}: {wrong}");
            }
        }
    }
}

/// A success answer, or what the error was.
fn ok<T>(result: Result<ResponseValue<T>, Error<types::ErrorBody>>) -> Result<T, String> {
    match result {
        Ok(value) => Ok(value.into_inner()),
        Err(Error::ErrorResponse(body)) => Err(format!(
            "{} {}: {}",
            body.status(),
            body.error.code,
            body.error.message
        )),
        Err(e) => Err(e.to_string()),
    }
}

/// The documented error answer: this status, code and field.
fn refused<T>(
    result: Result<ResponseValue<T>, Error<types::ErrorBody>>,
    status: u16,
    code: ErrorCode,
    field: &str,
) -> Outcome {
    match result {
        Err(Error::ErrorResponse(body)) => {
            let seen = (
                body.status().as_u16(),
                body.error.code,
                body.error.field.clone(),
            );
            if seen == (status, code, Some(field.to_string())) {
                Ok(format!("{status} {code} on `{field}`"))
            } else {
                Err(format!(
                    "expected {status} {code} on `{field}`, got {} {} on {:?}",
                    seen.0, seen.1, seen.2
                ))
            }
        }
        Ok(value) => Err(format!("accepted: {}", value.status())),
        Err(e) => Err(format!("not the typed error body: {e}")),
    }
}

/// A bytes answer (SVG, CSV): its content type starts with `media`, and its
/// text with `start`.
async fn text(
    result: Result<ResponseValue<ByteStream>, Error<types::ErrorBody>>,
    media: &str,
    start: &str,
) -> Result<String, String> {
    let value = result.map_err(|e| match e {
        Error::ErrorResponse(body) => format!("{} {}", body.status(), body.error.message),
        e => e.to_string(),
    })?;
    let content_type = value
        .headers()
        .get(reqwest::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_string();
    if !content_type.starts_with(media) {
        return Err(format!("Content-Type {content_type:?}, expected {media}"));
    }
    let bytes = value
        .into_inner()
        .into_inner()
        .try_fold(Vec::new(), |mut all, chunk| async move {
            all.extend_from_slice(&chunk);
            Ok(all)
        })
        .await
        .map_err(|e| e.to_string())?;
    let body = String::from_utf8(bytes).map_err(|e| e.to_string())?;
    if !body.trim_start().starts_with(start) {
        return Err(format!(
            "does not start with {start:?}: {:?}",
            &body[..body.len().min(60)]
        ));
    }
    Ok(body)
}

fn positive_finite(name: &str, value: Option<f64>) -> Result<f64, String> {
    match value {
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        other => Err(format!("{name} = {other:?}, expected finite and > 0")),
    }
}

fn check(condition: bool, wrong: impl FnOnce() -> String) -> Result<(), String> {
    if condition {
        Ok(())
    } else {
        Err(wrong())
    }
}

/// The state of the paper's figures: N = 1, J = 0.3, H = 0.05.
fn invariants() -> types::InvariantsDto {
    types::InvariantsDto {
        n: 1.0,
        j: 0.3,
        h: 0.05,
    }
}

fn amplitudes() -> types::AmplitudesDto {
    let c = |re, im| types::ComplexDto { re, im };
    types::AmplitudesDto {
        a: c(0.6, 0.0),
        b: c(0.3, 0.1),
        c: c(0.2, -0.1),
    }
}

fn state_of_invariants(h: f64) -> types::StateRequest {
    types::StateRequest::Invariants(types::StateFromInvariants {
        alpha: None,
        invariants: types::InvariantsDto { h, ..invariants() },
        spring: None,
    })
}

fn over_periods(periods: f64, samples: u64) -> types::TrajectoryRequestDto {
    types::TrajectoryRequestDto::OverPeriods(types::TrajectoryOverPeriods {
        method: None,
        model: None,
        periods,
        samples: std::num::NonZeroU64::new(samples).expect("samples > 0"),
        spring: None,
        state: types::TrajectoryStateDto::Invariants(types::InitialInvariants {
            invariants: invariants(),
        }),
        t_start: None,
    })
}

async fn envelope(client: &Client, report: &mut Report) {
    let outcome = async {
        let e = ok(client
            .get_envelope(
                None,
                None,
                Some(0.05),
                Some(0.3),
                None,
                Some(1.0),
                None,
                None,
                None,
                None,
                None,
                None,
                None,
                None,
            )
            .await)?;
        let period = positive_finite("pulsation.period", e.pulsation.period)?;
        check((0.0..=1.0).contains(&e.pulsation.p), || {
            format!("p = {}", e.pulsation.p)
        })?;
        Ok(format!(
            "period {period:.6}, p {:.6}, {:?}",
            e.pulsation.p, e.regime
        ))
    }
    .await;
    report.record("get_envelope", "N=1 J=0.3 H=0.05", outcome);
    let bad = client
        .get_envelope(
            None,
            None,
            Some(0.2),
            Some(0.5),
            None,
            Some(1.0),
            None,
            None,
            None,
            None,
            None,
            None,
            None,
            None,
        )
        .await;
    report.record(
        "get_envelope",
        "H beyond h_max",
        refused(bad, 422, ErrorCode::OutsideAccessibleDomain, "h"),
    );

    let outcome = async {
        let body = types::StateRequest::Amplitudes(types::StateFromAmplitudes {
            alpha: None,
            amplitudes: amplitudes(),
            spring: Some(types::SpringDto {
                g: 9.81,
                length: 1.0,
                omega_z: None,
            }),
        });
        let e = ok(client.post_envelope(&body).await)?;
        let period = positive_finite("pulsation.period", e.pulsation.period)?;
        let physical = e.physical.ok_or("no `physical` block for a spring")?;
        positive_finite("physical.pulsation_period", physical.pulsation_period)?;
        Ok(format!(
            "period {period:.6}, physical period {:?} s",
            physical.pulsation_period
        ))
    }
    .await;
    report.record("post_envelope", "amplitudes with a spring", outcome);
    let bad = client.post_envelope(&state_of_invariants(0.9)).await;
    report.record(
        "post_envelope",
        "H beyond h_max",
        refused(bad, 422, ErrorCode::OutsideAccessibleDomain, "invariants.h"),
    );
}

async fn precession(client: &Client, report: &mut Report) {
    let outcome = async {
        let p = ok(client
            .get_precession(
                None,
                None,
                Some(0.05),
                Some(0.3),
                None,
                Some(1.0),
                None,
                None,
                None,
                None,
                None,
                None,
                None,
                None,
            )
            .await)?;
        check(p.exact.deg.is_finite() && p.exact.deg.abs() <= 90.0, || {
            format!("exact {} deg", p.exact.deg)
        })?;
        check(!p.methods.is_empty(), || "no methods".into())?;
        Ok(format!(
            "exact {:.6} deg, {} methods",
            p.exact.deg,
            p.methods.len()
        ))
    }
    .await;
    report.record("get_precession", "N=1 J=0.3 H=0.05", outcome);
    let bad = client
        .get_precession(
            Some(2.0),
            None,
            Some(0.05),
            Some(0.3),
            None,
            Some(1.0),
            None,
            None,
            None,
            None,
            None,
            None,
            None,
            None,
        )
        .await;
    report.record(
        "get_precession",
        "alpha = 2",
        refused(bad, 422, ErrorCode::OutOfRange, "alpha"),
    );

    let outcome = async {
        let body = state_of_invariants(0.05);
        let p = ok(client.post_precession(&body).await)?;
        let e = ok(client.post_envelope(&body).await)?;
        check(p.exact.rad == e.precession.rad, || {
            format!(
                "precession {} rad, envelope says {}",
                p.exact.rad, e.precession.rad
            )
        })?;
        Ok(format!("exact {:.6} rad, as /envelope", p.exact.rad))
    }
    .await;
    report.record("post_precession", "invariants", outcome);
    let bad = types::StateRequest::Invariants(types::StateFromInvariants {
        alpha: Some(2.0),
        invariants: invariants(),
        spring: None,
    });
    let bad = client.post_precession(&bad).await;
    report.record(
        "post_precession",
        "alpha = 2",
        refused(bad, 422, ErrorCode::OutOfRange, "alpha"),
    );
}

async fn trajectory(client: &Client, report: &mut Report) {
    let outcome = async {
        let t = ok(client.post_trajectory(None, &over_periods(1.0, 3)).await)?;
        check(t.series.t.len() == 3 && t.samples == 3, || {
            format!("{} samples, expected 3", t.series.t.len())
        })?;
        check(t.series.abs_c.iter().all(|v| v.is_finite()), || {
            "|C| not finite".into()
        })?;
        positive_finite("envelope.period", t.envelope.period)?;
        Ok(format!("3 samples, t_end {:.6}", t.series.t[2]))
    }
    .await;
    report.record("post_trajectory", "one period, 3 samples", outcome);
    let outcome = async {
        let body = types::TrajectoryRequestDto::UntilTime(types::TrajectoryUntilTime {
            method: None,
            model: None,
            samples: std::num::NonZeroU64::new(5).expect("5"),
            spring: None,
            state: types::TrajectoryStateDto::Amplitudes(types::InitialAmplitudes {
                amplitudes: amplitudes(),
            }),
            t_end: 3.0,
            t_start: Some(1.0),
        });
        let t = ok(client.post_trajectory(None, &body).await)?;
        let (first, last) = (t.series.t.first().copied(), t.series.t.last().copied());
        check(
            t.series.t.len() == 5 && first == Some(1.0) && last == Some(3.0),
            || format!("t = {:?}, expected 5 samples on [1, 3]", t.series.t),
        )?;
        Ok("5 samples on [1, 3]".into())
    }
    .await;
    report.record("post_trajectory", "amplitudes until t = 3", outcome);
    let bad = client.post_trajectory(None, &over_periods(-1.0, 3)).await;
    report.record(
        "post_trajectory",
        "periods = -1",
        refused(bad, 422, ErrorCode::OutOfRange, "periods"),
    );

    let outcome = async {
        let t = ok(client
            .get_trajectory(
                None,
                None,
                Some(0.05),
                Some(0.3),
                None,
                None,
                None,
                Some(1.0),
                None,
                None,
                std::num::NonZeroU64::new(5),
                Some(3.0),
                Some(1.0),
                None,
                None,
                None,
                None,
                None,
                None,
                None,
            )
            .await)?;
        check(t.series.t.len() == 5, || {
            format!("{} samples, expected 5", t.series.t.len())
        })?;
        Ok(format!("5 samples, {:?} {:?}", t.model, t.method))
    }
    .await;
    report.record("get_trajectory", "N=1 J=0.3 H=0.05 on [1, 3]", outcome);
    let bad = client
        .get_trajectory(
            None,
            None,
            Some(0.05),
            Some(0.3),
            None,
            None,
            None,
            Some(1.0),
            None,
            Some(-1.0),
            std::num::NonZeroU64::new(3),
            None,
            None,
            None,
            None,
            None,
            None,
            None,
            None,
            None,
        )
        .await;
    report.record(
        "get_trajectory",
        "periods = -1",
        refused(bad, 422, ErrorCode::OutOfRange, "periods"),
    );

    let outcome = async {
        let csv = text(
            client.post_trajectory_csv(&over_periods(1.0, 3)).await,
            "text/csv",
            "t,",
        )
        .await?;
        let rows = csv.lines().count();
        check(rows == 4, || {
            format!("{rows} lines, expected a header and 3 rows")
        })?;
        Ok("a header and 3 rows".into())
    }
    .await;
    report.record("post_trajectory_csv", "one period, 3 samples", outcome);
    let bad = client.post_trajectory_csv(&over_periods(-1.0, 3)).await;
    report.record(
        "post_trajectory_csv",
        "periods = -1",
        refused(bad, 422, ErrorCode::OutOfRange, "periods"),
    );
}

async fn inverse(client: &Client, report: &mut Report) {
    let outcome = async {
        let body = types::InverseRequest::Degrees(types::InverseInDegrees {
            alpha: None,
            method: None,
            n: 1.0,
            p: 0.9,
            pendulum: None,
            precession_deg: 30.0,
        });
        let r = ok(client.post_inverse(&body).await)?;
        check((r.achieved.precession_deg - 30.0).abs() <= 1e-9, || {
            format!("achieved {} deg, asked 30", r.achieved.precession_deg)
        })?;
        // The invariants found give that envelope back.
        let e = ok(client
            .post_envelope(&state_of_invariants_of(&r.invariants))
            .await)?;
        check(
            (e.precession.deg - 30.0).abs() <= 1e-6 && (e.pulsation.p - 0.9).abs() <= 1e-6,
            || {
                format!(
                    "/envelope of the answer: {} deg, p {}",
                    e.precession.deg, e.pulsation.p
                )
            },
        )?;
        Ok(format!(
            "J {:.6} H {:.6} in {} iterations, /envelope agrees",
            r.invariants.j, r.invariants.h, r.iterations
        ))
    }
    .await;
    report.record("post_inverse", "P=0.9 at 30 deg", outcome);
    let bad = types::InverseRequest::Degrees(types::InverseInDegrees {
        alpha: None,
        method: None,
        n: 1.0,
        p: 1.5,
        pendulum: None,
        precession_deg: 30.0,
    });
    let bad = client.post_inverse(&bad).await;
    report.record(
        "post_inverse",
        "P = 1.5",
        refused(bad, 422, ErrorCode::OutOfRange, "p"),
    );

    let outcome = async {
        let r = ok(client
            .get_inverse(
                None,
                Some(9.81),
                Some(1.0),
                None,
                1.0e-3,
                0.9,
                Some(45.0),
                None,
                None,
            )
            .await)?;
        check((r.achieved.precession_deg - 45.0).abs() <= 1e-9, || {
            format!("achieved {} deg, asked 45", r.achieved.precession_deg)
        })?;
        let bob = r.initial_conditions.pendulum.ok_or("no bob for a spring")?;
        Ok(format!("achieved 45 deg, the bob at {bob:?}")
            .chars()
            .take(100)
            .collect())
    }
    .await;
    report.record("get_inverse", "P=0.9 at 45 deg, a spring", outcome);
    let bad = client
        .get_inverse(None, None, None, None, 1.0, 1.5, Some(30.0), None, None)
        .await;
    report.record(
        "get_inverse",
        "P = 1.5",
        refused(bad, 422, ErrorCode::OutOfRange, "p"),
    );
}

fn state_of_invariants_of(i: &types::InvariantsNjhOut) -> types::StateRequest {
    types::StateRequest::Invariants(types::StateFromInvariants {
        alpha: None,
        invariants: types::InvariantsDto {
            n: i.n,
            j: i.j,
            h: i.h,
        },
        spring: None,
    })
}

async fn envelopes(client: &Client, report: &mut Report) {
    let outcome = async {
        // Three states, the last outside the accessible domain.
        let body = types::EnvelopesRequest::Invariants(types::EnvelopesFromInvariants {
            alpha: None,
            fields: Some(vec![
                types::EnvelopeField::Period,
                types::EnvelopeField::PrecessionRad,
            ]),
            n: vec![Some(1.0), Some(1.0), Some(1.0)],
            j: vec![Some(0.3), Some(0.0), Some(0.5)],
            h: vec![Some(0.05), Some(0.1), Some(0.2)],
        });
        let r = ok(client.post_envelopes(None, None, &body).await)?;
        check(r.rows == 3 && r.summary.rows == 3, || {
            format!("{} rows for 3 states", r.rows)
        })?;
        check(r.summary.ok == 2 && r.summary.failed == 1, || {
            format!(
                "ok {} failed {}, expected 2 and 1",
                r.summary.ok, r.summary.failed
            )
        })?;
        check(
            r.columns.error[2].as_deref() == Some("outside_accessible_domain"),
            || format!("row 3's error: {:?}", r.columns.error[2]),
        )?;
        let period = r.columns.period.as_ref().ok_or("no period column")?;
        let single = ok(client.post_envelope(&state_of_invariants(0.05)).await)?;
        check(period[0] == single.pulsation.period, || {
            format!(
                "row 1's period {:?}, /envelope says {:?}",
                period[0], single.pulsation.period
            )
        })?;
        Ok("3 rows: 2 ok, 1 outside_accessible_domain; row 1 as /envelope".into())
    }
    .await;
    report.record("post_envelopes", "3 states, 1 bad", outcome);
    let ragged = types::EnvelopesRequest::Invariants(types::EnvelopesFromInvariants {
        alpha: None,
        fields: None,
        n: vec![Some(1.0), Some(1.0)],
        j: vec![Some(0.3)],
        h: vec![Some(0.05), Some(0.05)],
    });
    let bad = client.post_envelopes(None, None, &ragged).await;
    report.record(
        "post_envelopes",
        "columns of unequal length",
        refused(bad, 422, ErrorCode::InvalidBody, "j"),
    );
}

async fn map(client: &Client, report: &mut Report) {
    let outcome = async {
        let m = ok(client.get_map(None, None, Some(1.0), 5, 6, None).await)?;
        check(
            m.j.len() == 6
                && m.u.len() == 5
                && m.p.len() == 6
                && m.p.iter().all(|row| row.len() == 5),
            || {
                format!(
                    "grid {} j by {} u (p {} rows), expected 6 by 5, p[j][u]",
                    m.j.len(),
                    m.u.len(),
                    m.p.len()
                )
            },
        )?;
        check(
            m.p.iter().flatten().all(|p| (0.0..=1.0).contains(p)),
            || "p outside [0, 1]".into(),
        )?;
        // Without `fields` the summary comes (it is optional: absent when
        // `fields` leaves out its inputs).
        let summary = m
            .summary
            .as_ref()
            .ok_or_else(|| "no summary without fields".to_string())?;
        Ok(format!("6 x 5 grid, best alpha {:?}", summary.best_alpha)
            .chars()
            .take(100)
            .collect())
    }
    .await;
    report.record("get_map", "nj=6 nh=5", outcome);
    let bad = client
        .get_map(None, None, Some(1.0), 1000, 1000, None)
        .await;
    report.record(
        "get_map",
        "nj = nh = 1000",
        refused(bad, 422, ErrorCode::OutOfRange, "nj"),
    );
}

async fn plots(client: &Client, report: &mut Report) {
    let outcome = text(
        client
            .plot_bloom_svg(None, None, None, Some(0.9), None, Some(80.0), None)
            .await,
        "image/svg+xml",
        "<svg",
    )
    .await
    .map(|svg| format!("{} bytes of SVG", svg.len()));
    report.record("plot_bloom_svg", "P=0.9 at 80 deg", outcome);
    let bad = client
        .plot_bloom_svg(None, None, None, Some(2.0), None, Some(80.0), None)
        .await;
    report.record(
        "plot_bloom_svg",
        "P = 2",
        refused(bad, 422, ErrorCode::OutOfRange, "p"),
    );

    let quantity = types::PlotMapSvgQuantity::Precession;
    let outcome = text(
        client
            .plot_map_svg(None, None, Some(10), Some(10), quantity, None)
            .await,
        "image/svg+xml",
        "<svg",
    )
    .await
    .map(|svg| format!("{} bytes of SVG", svg.len()));
    report.record("plot_map_svg", "precession, 10 x 10", outcome);
    let bad = client
        .plot_map_svg(Some(5.0), None, None, None, quantity, None)
        .await;
    report.record(
        "plot_map_svg",
        "alpha = 5",
        refused(bad, 422, ErrorCode::OutOfRange, "alpha"),
    );

    let outcome = text(
        client
            .plot_trajectory_svg(Some(0.05), Some(0.3), None, None, Some(3.0), None, None)
            .await,
        "image/svg+xml",
        "<svg",
    )
    .await
    .map(|svg| format!("{} bytes of SVG", svg.len()));
    report.record("plot_trajectory_svg", "J=0.3 H=0.05, 3 periods", outcome);
    let bad = client
        .plot_trajectory_svg(Some(0.05), Some(0.3), None, None, Some(-1.0), None, None)
        .await;
    report.record(
        "plot_trajectory_svg",
        "periods = -1",
        refused(bad, 422, ErrorCode::OutOfRange, "periods"),
    );
}

async fn health(client: &Client, report: &mut Report) {
    let outcome = ok(client.get_healthz().await).and_then(|h| {
        if h.status == "ok" {
            Ok("ok".into())
        } else {
            Err(format!("status {:?}", h.status))
        }
    });
    report.record("get_healthz", "liveness", outcome);
    let outcome = ok(client.get_readyz().await).and_then(|h| {
        if h.status == "ok" {
            Ok(h.status)
        } else {
            Err(format!("status {:?}", h.status))
        }
    });
    report.record("get_readyz", "readiness", outcome);
}

#[tokio::main(flavor = "current_thread")]
async fn main() -> ExitCode {
    let Some(base) = std::env::args().nth(1) else {
        eprintln!("usage: swinging-spring-rust-client BASE_URL");
        return ExitCode::from(2);
    };
    let client = Client::new(base.trim_end_matches('/'));
    let mut report = Report::default();
    health(&client, &mut report).await;
    envelope(&client, &mut report).await;
    precession(&client, &mut report).await;
    trajectory(&client, &mut report).await;
    inverse(&client, &mut report).await;
    envelopes(&client, &mut report).await;
    map(&client, &mut report).await;
    plots(&client, &mut report).await;
    println!("{} calls, {} failed", report.calls, report.failed);
    if report.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
