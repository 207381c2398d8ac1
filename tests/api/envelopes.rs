//! `POST /envelopes` and the Arrow form of `GET /map`: every value equal to
//! the single-state answer bit for bit (JSON and Arrow), bad rows reported
//! per row, every limit a 4xx.

use crate::helpers::{assert_error, get, send, send_with, Reply};
use arrow_array::types::Int8Type;
use arrow_array::{Array, DictionaryArray, Float64Array, RecordBatch, StringArray};
use arrow_ipc::reader::StreamReader;
use arrow_ipc::writer::StreamWriter;
use arrow_schema::{DataType, Field, Schema};
use axum::body::Body;
use axum::http::{Request, StatusCode};
use http_body_util::BodyExt;
use serde_json::{json, Value};
use std::sync::Arc;
use swinging_spring::http::{app, AppState, Settings};
use swinging_spring::solver::h_max;
use tower::ServiceExt;

const ARROW: &str = "application/vnd.apache.arrow.stream";

/// Every field of the answer.
const ALL_FIELDS: &str = "n,j,h,h_max,c1_sq,c2_sq,c3_sq,p,p_approx,period,frequency,ep_frequency,\
precession_rad,precession_deg,precession_rate,m,k_complete,regime,dgc_rad,alternative_rad,\
optimal_rad,elliptic_parabolic_rad,appendix_c_rad";

/// States over the domain, away from `n = 1` and from `j, h ≥ 0`, with its
/// corners (homoclinic, conical, the edge `h = h_max`, `h = 0`) and bad rows
/// in the middle and last.
fn states() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut n, mut j, mut h) = (vec![], vec![], vec![]);
    for &scale in &[1.0, 2.5, 3e-4] {
        for &jf in &[0.0, 0.05, -0.3, 0.7, -0.999, 1.0] {
            for &u in &[0.0, 0.3, -0.6, 1.0, -1.0] {
                let jj = jf * scale;
                n.push(scale);
                j.push(jj);
                h.push(u * h_max(scale, jj));
            }
        }
    }
    // Bad rows: h beyond h_max, |j| > n, and (last) h beyond h_max again.
    for (a, b, c) in [(1.0, 0.5, 0.2), (1.0, 1.5, 0.0), (2.0, 0.1, 9.0)] {
        n.insert(n.len() / 2, a);
        j.insert(j.len() / 2, b);
        h.insert(h.len() / 2, c);
    }
    n.push(1.0);
    j.push(0.3);
    h.push(1.0);
    (n, j, h)
}

async fn post(
    uri: &str,
    content_type: &str,
    accept: &str,
    body: Vec<u8>,
) -> (StatusCode, String, Vec<u8>) {
    post_with(Settings::default(), uri, content_type, accept, body).await
}

async fn post_with(
    settings: Settings,
    uri: &str,
    content_type: &str,
    accept: &str,
    body: Vec<u8>,
) -> (StatusCode, String, Vec<u8>) {
    let request = Request::post(uri)
        .header("content-type", content_type)
        .header("accept", accept)
        .body(Body::from(body))
        .expect("request");
    let response = app(AppState::new(&settings))
        .oneshot(request)
        .await
        .expect("infallible");
    let status = response.status();
    let content_type = response
        .headers()
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_string();
    let bytes = response
        .into_body()
        .collect()
        .await
        .expect("body")
        .to_bytes()
        .to_vec();
    (status, content_type, bytes)
}

fn arrow_stream(columns: &[(&str, &[f64])], batch_rows: usize) -> Vec<u8> {
    let schema = Arc::new(Schema::new(
        columns
            .iter()
            .map(|(name, _)| Field::new(*name, DataType::Float64, true))
            .collect::<Vec<_>>(),
    ));
    let mut writer = StreamWriter::try_new(Vec::new(), &schema).expect("writer");
    let rows = columns[0].1.len();
    let mut start = 0;
    while start < rows {
        let end = rows.min(start + batch_rows);
        let arrays = columns
            .iter()
            .map(|(_, v)| {
                let slice: Vec<Option<f64>> = v[start..end]
                    .iter()
                    .map(|x| (!x.is_nan()).then_some(*x))
                    .collect();
                Arc::new(Float64Array::from(slice)) as Arc<dyn Array>
            })
            .collect();
        writer
            .write(&RecordBatch::try_new(schema.clone(), arrays).expect("batch"))
            .expect("write");
        start = end;
    }
    writer.finish().expect("finish");
    writer.into_inner().expect("bytes")
}

fn read_arrow(bytes: &[u8]) -> (Arc<Schema>, Vec<RecordBatch>) {
    let reader = StreamReader::try_new(bytes, None).expect("an Arrow stream");
    let schema = reader.schema();
    let batches = reader.collect::<Result<Vec<_>, _>>().expect("batches");
    (schema, batches)
}

/// A column of an Arrow answer as JSON values (`null` for nulls).
fn arrow_column(batches: &[RecordBatch], name: &str) -> Vec<Value> {
    let mut out = vec![];
    for batch in batches {
        let array = batch
            .column_by_name(name)
            .unwrap_or_else(|| panic!("no column {name}"));
        if let Some(numbers) = array.as_any().downcast_ref::<Float64Array>() {
            out.extend((0..numbers.len()).map(|i| {
                if numbers.is_null(i) {
                    Value::Null
                } else {
                    json!(numbers.value(i))
                }
            }));
        } else if let Some(labels) = array.as_any().downcast_ref::<DictionaryArray<Int8Type>>() {
            let names = labels
                .values()
                .as_any()
                .downcast_ref::<StringArray>()
                .expect("names");
            out.extend(labels.keys().iter().map(|key| match key {
                Some(k) => json!(names.value(k as usize)),
                None => Value::Null,
            }));
        } else if let Some(text) = array.as_any().downcast_ref::<StringArray>() {
            out.extend((0..text.len()).map(|i| {
                if text.is_null(i) {
                    Value::Null
                } else {
                    json!(text.value(i))
                }
            }));
        } else {
            panic!("column {name} is {:?}", array.data_type());
        }
    }
    out
}

/// The single-state answers a field of the batch must equal.
fn single_value(envelope: &Value, precession: &Value, field: &str) -> Value {
    let method = |name: &str| {
        precession["methods"]
            .as_array()
            .and_then(|methods| methods.iter().find(|m| m["method"] == name))
            .map(|m| m["rad"].clone())
            .unwrap_or_else(|| panic!("no method {name}"))
    };
    match field {
        "n" | "j" | "h" => envelope["invariants"][field].clone(),
        "h_max" => envelope["invariants"]["h_max"].clone(),
        "c1_sq" | "c2_sq" | "c3_sq" => envelope["roots"][field].clone(),
        "p" | "p_approx" | "period" | "frequency" | "ep_frequency" => {
            envelope["pulsation"][field].clone()
        }
        "precession_rad" => envelope["precession"]["rad"].clone(),
        "precession_deg" => envelope["precession"]["deg"].clone(),
        "precession_rate" => envelope["precession"]["rate"].clone(),
        "m" | "k_complete" => envelope["elliptic"][field].clone(),
        "regime" => envelope["regime"].clone(),
        "dgc_rad" => method("dgc"),
        "alternative_rad" => method("alternative"),
        "optimal_rad" => method("optimal"),
        "elliptic_parabolic_rad" => method("elliptic_parabolic"),
        "appendix_c_rad" => method("appendix_c"),
        other => panic!("no single-state value for {other}"),
    }
}

/// Equal as the same double (or both null, or the same string).
fn same(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x.to_bits() == y.to_bits(),
        _ => a == b,
    }
}

#[tokio::test]
async fn every_row_equals_the_single_state_answers_bit_for_bit_in_json_and_arrow() {
    let (n, j, h) = states();
    // JSON with the options in the body, Arrow with them in the query.
    let fields: Vec<&str> = ALL_FIELDS.split(',').collect();
    let body = json!({"n": n, "j": j, "h": h, "alpha": 0.3, "fields": fields});
    let (status, content_type, bytes) = post(
        "/envelopes",
        "application/json",
        "*/*",
        body.to_string().into_bytes(),
    )
    .await;
    assert_eq!(
        status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&bytes)
    );
    assert_eq!(content_type, "application/json");
    let answer: Value = serde_json::from_slice(&bytes).expect("JSON");
    let arrow = arrow_stream(&[("n", &n), ("j", &j), ("h", &h)], 17);
    let uri = format!("/envelopes?alpha=0.3&fields={ALL_FIELDS}");
    let (status, content_type, arrow_bytes) = post(&uri, ARROW, ARROW, arrow).await;
    assert_eq!(
        status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&arrow_bytes)
    );
    assert_eq!(content_type, ARROW);
    let (schema, batches) = read_arrow(&arrow_bytes);
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    assert_eq!(
        names,
        [fields.clone(), vec!["error", "error_detail"]].concat()
    );
    let rows = n.len();
    assert_eq!(answer["rows"], rows);
    let mut failed = 0;
    for i in 0..rows {
        let query = format!("n={:?}&j={:?}&h={:?}&alpha=0.3", n[i], j[i], h[i]);
        let envelope = get(&format!("/envelope?{query}")).await;
        let error = &answer["columns"]["error"][i];
        assert_eq!(&arrow_column(&batches, "error")[i], error, "row {i}");
        if envelope.status != StatusCode::OK {
            failed += 1;
            assert_eq!(error, &envelope.json["error"]["code"], "row {i}");
            assert!(answer["columns"]["error_detail"][i].is_string(), "row {i}");
            for field in &fields {
                assert!(answer["columns"][field][i].is_null(), "row {i}: {field}");
                assert!(
                    arrow_column(&batches, field)[i].is_null(),
                    "row {i}: {field}"
                );
            }
            continue;
        }
        assert!(error.is_null(), "row {i}: {error}");
        let precession = get(&format!("/precession?{query}")).await;
        assert_eq!(precession.status, StatusCode::OK);
        for field in &fields {
            let want = single_value(&envelope.json, &precession.json, field);
            let json_value = &answer["columns"][field][i];
            let arrow_value = &arrow_column(&batches, field)[i];
            assert!(
                same(json_value, &want),
                "row {i} {field}: JSON {json_value} vs single {want}"
            );
            assert!(
                same(arrow_value, &want),
                "row {i} {field}: Arrow {arrow_value} vs single {want}"
            );
        }
    }
    assert_eq!(failed, 4, "the four bad rows, one of them the last");
    assert!(
        answer["columns"]["error"][rows - 1].is_string(),
        "the last row is bad"
    );
    assert_eq!(answer["summary"]["failed"], failed);
    assert_eq!(answer["summary"]["ok"], rows - failed);
    let metadata = schema.metadata();
    assert_eq!(metadata.get("failed").map(String::as_str), Some("4"));
    assert_eq!(metadata.get("rows"), Some(&rows.to_string()));
    assert_eq!(
        answer["summary"]["errors"],
        json!([{"code": "out_of_range", "rows": 1}, {"code": "outside_accessible_domain", "rows": 3}])
    );
}

#[tokio::test]
async fn amplitude_columns_and_nulls_fail_their_rows_only() {
    let c = |v: &[f64]| v.to_vec();
    let body = json!({
        "a_re": c(&[0.6, 0.0, 0.1]), "a_im": [0.0, 0.0, null],
        "b_re": c(&[0.3, 0.0, 0.2]), "b_im": c(&[0.1, 0.0, 0.0]),
        "c_re": c(&[0.2, 0.0, 0.3]), "c_im": c(&[-0.1, 0.0, 0.0]),
        "fields": ["p", "precession_rad", "n"],
    });
    let (status, _, bytes) = post(
        "/envelopes",
        "application/json",
        "",
        body.to_string().into_bytes(),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    let answer: Value = serde_json::from_slice(&bytes).expect("JSON");
    let single = send(
        Request::post("/envelope")
            .header("content-type", "application/json")
            .body(Body::from(
                json!({"amplitudes": {"a": {"re": 0.6, "im": 0.0}, "b": {"re": 0.3, "im": 0.1}, "c": {"re": 0.2, "im": -0.1}}})
                    .to_string(),
            ))
            .expect("request"),
    )
    .await;
    assert!(same(
        &answer["columns"]["p"][0],
        &single.json["pulsation"]["p"]
    ));
    assert!(same(
        &answer["columns"]["precession_rad"][0],
        &single.json["precession"]["rad"]
    ));
    assert!(same(
        &answer["columns"]["n"][0],
        &single.json["invariants"]["n"]
    ));
    assert_eq!(
        answer["columns"]["error"],
        json!([null, "out_of_range", "not_finite"])
    );
    assert_eq!(
        answer["columns"]["p"],
        json!([answer["columns"]["p"][0], null, null])
    );
}

#[tokio::test]
async fn map_in_arrow_holds_the_json_arrays_row_major() {
    let json_reply =
        get("/map?n=2&nj=6&nh=4&fields=precession_rad,period,error_deg_elliptic_parabolic,summary")
            .await;
    assert_eq!(json_reply.status, StatusCode::OK);
    assert!(
        json_reply.json.get("p").is_none(),
        "only the arrays asked for"
    );
    let request = Request::get(
        "/map?n=2&nj=6&nh=4&fields=precession_rad,period,error_deg_elliptic_parabolic,summary",
    )
    .header("accept", ARROW)
    .body(Body::empty())
    .expect("request");
    let response = app(AppState::new(&Settings::default()))
        .oneshot(request)
        .await
        .expect("infallible");
    assert_eq!(response.status(), StatusCode::OK);
    assert_eq!(response.headers()["content-type"], ARROW);
    assert_eq!(response.headers()["vary"], "accept, accept-encoding");
    assert_ne!(response.headers()["etag"], json_reply.headers["etag"]);
    let bytes = response
        .into_body()
        .collect()
        .await
        .expect("body")
        .to_bytes();
    let (schema, batches) = read_arrow(&bytes);
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    assert_eq!(
        names,
        [
            "j",
            "u",
            "h",
            "precession_rad",
            "period",
            "error_deg_elliptic_parabolic"
        ]
    );
    assert_eq!(schema.metadata().get("nj").map(String::as_str), Some("6"));
    assert_eq!(schema.metadata().get("nh").map(String::as_str), Some("4"));
    assert_eq!(schema.metadata().get("n").map(String::as_str), Some("2.0"));
    let summary: Value = serde_json::from_str(&schema.metadata()["summary"]).expect("summary");
    assert_eq!(summary, json_reply.json["summary"]);
    for name in ["precession_rad", "period", "error_deg_elliptic_parabolic"] {
        let flat: Vec<Value> = json_reply.json[name]
            .as_array()
            .expect("rows")
            .iter()
            .flat_map(|row| row.as_array().expect("row").clone())
            .collect();
        let column = arrow_column(&batches, name);
        assert_eq!(column.len(), 24);
        for (k, (a, b)) in column.iter().zip(&flat).enumerate() {
            assert!(same(a, b), "{name}[{k}]: {a} vs {b}");
        }
    }
    let (j, u, h) = (
        arrow_column(&batches, "j"),
        arrow_column(&batches, "u"),
        arrow_column(&batches, "h"),
    );
    for k in 0..24 {
        let (i, l) = (k / 4, k % 4);
        assert!(same(&j[k], &json_reply.json["j"][i]));
        assert!(same(&u[k], &json_reply.json["u"][l]));
        let want = json_reply.json["u"][l].as_f64().expect("u")
            * json_reply.json["h_max"][i].as_f64().expect("h_max");
        assert!(same(&h[k], &json!(want)), "h[{k}]");
    }
    let eps = arrow_column(&batches, "error_deg_elliptic_parabolic");
    assert_eq!(
        eps.iter().filter(|v| v.is_null()).count(),
        6,
        "null at h = 0 of each j"
    );
}

fn reply_of(status: StatusCode, content_type: String, bytes: Vec<u8>) -> Reply {
    Reply {
        status,
        content_type,
        json: serde_json::from_slice(&bytes).unwrap_or(Value::Null),
        text: String::from_utf8_lossy(&bytes).into_owned(),
        headers: Default::default(),
    }
}

#[tokio::test]
async fn every_limit_and_malformed_batch_is_a_4xx_with_the_error_body() {
    let small = Settings {
        max_batch_states: 3,
        batch_body_limit: 4096,
        ..Settings::default()
    };
    let body = |v: Value| v.to_string().into_bytes();
    let check = |reply: (StatusCode, String, Vec<u8>), status, code, field: Option<&str>| {
        let reply = reply_of(reply.0, reply.1, reply.2);
        assert_error(&reply, status, code, field);
    };
    let four = json!({"n": [1, 1, 1, 1], "j": [0, 0, 0, 0], "h": [0, 0, 0, 0]});
    check(
        post_with(
            small.clone(),
            "/envelopes",
            "application/json",
            "",
            body(four),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("n"),
    );
    let three = json!({"n": [1, 1, 1], "j": [0, 0, 0], "h": [0, 0, 0]});
    let (status, _, _) = post_with(
        small.clone(),
        "/envelopes",
        "application/json",
        "",
        body(three),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "the limit itself is allowed");
    let large = json!({"n": vec![1.0; 1000], "j": vec![0.0; 1000], "h": vec![0.0; 1000]});
    check(
        post_with(
            small.clone(),
            "/envelopes",
            "application/json",
            "",
            body(large.clone()),
        )
        .await,
        StatusCode::PAYLOAD_TOO_LARGE,
        "payload_too_large",
        None,
    );
    // The batch limit is this route's: the others keep theirs.
    let (status, _, _) = post("/envelopes", "application/json", "", body(large)).await;
    assert_eq!(
        status,
        StatusCode::OK,
        "a body over the general 64 KiB but under 48 MiB"
    );
    check(
        post(
            "/envelopes",
            "application/json",
            "",
            body(json!({"n": [1, 1], "j": [0], "h": [0, 0]})),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_body",
        Some("j"),
    );
    check(
        post(
            "/envelopes",
            "application/json",
            "",
            body(json!({"n": [1], "j": [0], "h": [0], "a_re": [1]})),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_state",
        None,
    );
    check(
        post(
            "/envelopes",
            "application/json",
            "",
            body(json!({"n": [1], "j": [0]})),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_state",
        None,
    );
    check(
        post(
            "/envelopes",
            "application/json",
            "",
            body(json!({"n": [1], "j": [0], "h": [0], "x": 1})),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_body",
        Some("x"),
    );
    check(
        post(
            "/envelopes?alpha=0.3",
            "application/json",
            "",
            body(json!({"n": [1], "j": [0], "h": [0], "alpha": 0.3})),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_body",
        Some("alpha"),
    );
    check(
        post(
            "/envelopes?alpha=2",
            "application/json",
            "",
            body(json!({"n": [1], "j": [0], "h": [0]})),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("alpha"),
    );
    check(
        post(
            "/envelopes?fields=p,q",
            "application/json",
            "",
            body(json!({"n": [1], "j": [0], "h": [0]})),
        )
        .await,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        Some("fields"),
    );
    check(
        post(
            "/envelopes",
            "application/json",
            "",
            body(json!({"n": [1], "j": [0], "h": [0], "fields": []})),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_body",
        Some("fields"),
    );
    check(
        post("/envelopes", "text/csv", "", b"n,j,h\n1,0,0\n".to_vec()).await,
        StatusCode::UNSUPPORTED_MEDIA_TYPE,
        "unsupported_media_type",
        None,
    );
    check(
        post(
            "/envelopes",
            "application/json",
            "text/csv",
            body(json!({"n": [1], "j": [0], "h": [0]})),
        )
        .await,
        StatusCode::NOT_ACCEPTABLE,
        "not_acceptable",
        None,
    );
    check(
        post(
            "/envelopes",
            "application/json",
            "",
            b"{\"n\": [1,".to_vec(),
        )
        .await,
        StatusCode::BAD_REQUEST,
        "malformed_json",
        None,
    );
    check(
        post("/envelopes", ARROW, ARROW, b"not a stream".to_vec()).await,
        StatusCode::BAD_REQUEST,
        "malformed_arrow",
        None,
    );
    let ones = [1.0, 1.0];
    check(
        post(
            "/envelopes",
            ARROW,
            ARROW,
            arrow_stream(&[("n", &ones), ("j", &ones)], 8),
        )
        .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_body",
        None,
    );
    let mut arrow_big = vec![0.0; 600];
    arrow_big[0] = 1.0;
    check(
        post_with(
            small,
            "/envelopes",
            ARROW,
            ARROW,
            arrow_stream(
                &[("n", &arrow_big), ("j", &arrow_big), ("h", &arrow_big)],
                100,
            ),
        )
        .await,
        StatusCode::PAYLOAD_TOO_LARGE,
        "payload_too_large",
        None,
    );
}

#[tokio::test]
async fn an_empty_batch_is_an_empty_answer() {
    let (status, _, bytes) = post(
        "/envelopes",
        "application/json",
        "",
        br#"{"n": [], "j": [], "h": []}"#.to_vec(),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    let answer: Value = serde_json::from_slice(&bytes).expect("JSON");
    assert_eq!(answer["rows"], 0);
    assert_eq!(answer["columns"]["p"], json!([]));
    assert_eq!(
        answer["summary"],
        json!({"rows": 0, "ok": 0, "failed": 0, "errors": []})
    );
}

/// `--kernel` changes the speed only: on every path this CPU runs, the
/// batch (JSON and Arrow) and the map answer the scalar path's bytes.
#[tokio::test]
async fn every_kernel_setting_answers_the_same_bytes() {
    use swinging_spring::solver::lanes::KernelPath;
    let (n, j, h) = states();
    let fields: Vec<&str> = ALL_FIELDS.split(',').collect();
    let json_body = json!({"n": n, "j": j, "h": h, "fields": fields}).to_string();
    let arrow_body = arrow_stream(&[("n", &n), ("j", &j), ("h", &h)], 31);
    let arrow_uri = format!("/envelopes?fields={ALL_FIELDS}");
    let answers = |kernel: KernelPath| {
        let (json_body, arrow_body, arrow_uri) =
            (json_body.clone(), arrow_body.clone(), arrow_uri.clone());
        async move {
            let settings = Settings {
                kernel,
                ..Settings::default()
            };
            let json = post_with(
                settings.clone(),
                "/envelopes",
                "application/json",
                "application/json",
                json_body.into_bytes(),
            )
            .await;
            let arrow = post_with(settings.clone(), &arrow_uri, ARROW, ARROW, arrow_body).await;
            let map = send_with(
                settings,
                Request::get("/map?n=2.5&nj=7&nh=5")
                    .body(Body::empty())
                    .expect("request"),
            )
            .await;
            assert_eq!(json.0, StatusCode::OK);
            assert_eq!(arrow.0, StatusCode::OK);
            assert_eq!(map.status, StatusCode::OK);
            (json.2, arrow.2, map.text)
        }
    };
    let scalar = answers(KernelPath::Scalar).await;
    for path in KernelPath::available() {
        eprintln!("kernel {}", path.name());
        assert!(
            answers(path).await == scalar,
            "{}: other bytes",
            path.name()
        );
    }
}
