//! `/plot/*.svg`: well-formed SVG with the expected parts.

use crate::helpers::{assert_error, get_text, send};
use axum::body::Body;
use axum::http::{Request, StatusCode};

async fn svg(uri: &str) -> String {
    let (headers, text) = get_text(uri).await;
    assert_eq!(headers["content-type"], "image/svg+xml");
    text
}

/// Parse as XML; return (polylines, texts).
fn parts(text: &str) -> (usize, Vec<String>) {
    let doc = roxmltree::Document::parse(text).expect("well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert_eq!(doc.root_element().attribute("width"), Some("800"));
    let polylines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .count();
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    (polylines, texts)
}

#[tokio::test]
async fn bloom_has_two_series_axes_and_title() {
    let (polylines, texts) = parts(&svg("/plot/bloom.svg?p=0.9&precession_deg=45").await);
    assert!(polylines >= 2, "{polylines} polylines");
    assert!(
        texts
            .iter()
            .any(|t| t.contains("Bloom") && t.contains("45.00")),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t.contains("A_maj cos φ")));
    let (polylines, _) = parts(&svg("/plot/bloom.svg?n=1&j=0.3&h=0.05").await);
    assert!(polylines >= 2);
    // 80°: nine pulsations close the nine-pointed star.
    let (_, texts) = parts(&svg("/plot/bloom.svg?p=0.9&precession_deg=80&periods=9").await);
    assert!(
        texts.iter().any(|t| t.contains("(9 pulsations)")),
        "{texts:?}"
    );
}

#[tokio::test]
async fn trajectory_has_three_amplitudes_and_phi() {
    let (polylines, texts) = parts(&svg("/plot/trajectory.svg?j=0.3&h=0.05&periods=2").await);
    assert!(polylines >= 4, "{polylines} polylines");
    for label in ["|A|", "|B|", "|C|", "φ (rad)", "amplitude"] {
        assert!(
            texts.iter().any(|t| t.contains(label)),
            "{label} missing in {texts:?}"
        );
    }
}

#[tokio::test]
async fn maps_have_the_edge_curve_and_a_colour_bar() {
    for q in [
        "precession",
        "pulsation",
        "error_dgc",
        "error_alternative",
        "error_optimal",
        "error_appendix_c",
        "error_p_approx",
    ] {
        let text = svg(&format!("/plot/map.svg?quantity={q}&nj=20&nh=15")).await;
        let (polylines, texts) = parts(&text);
        assert!(polylines >= 1, "{q}: the h_max curve");
        assert!(texts.iter().any(|t| t == "J / N"), "{q}: {texts:?}");
        assert!(
            text.matches("<rect").count() >= 20 * 15,
            "{q}: cells and colour bar"
        );
    }
}

#[tokio::test]
async fn regimes_schematic_marks_the_special_solutions() {
    let (polylines, texts) = parts(&svg("/plot/map.svg?quantity=regimes").await);
    assert!(polylines >= 1, "the h_max curve");
    for label in ["conical", "homoclinic", "cup / cap", "planar"] {
        assert!(
            texts.iter().any(|t| t.contains(label)),
            "{label} missing in {texts:?}"
        );
    }
}

#[tokio::test]
async fn plot_errors() {
    let get = |uri: &'static str| send(Request::get(uri).body(Body::empty()).expect("request"));
    assert_error(
        &get("/plot/map.svg?quantity=colour").await,
        StatusCode::BAD_REQUEST,
        "invalid_query",
        None,
    );
    assert_error(
        &get("/plot/map.svg?quantity=precession&nj=1000").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("nj"),
    );
    assert_error(
        &get("/plot/bloom.svg?j=0.3").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_state",
        None,
    );
    assert_error(
        &get("/plot/bloom.svg?j=0&h=0").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        None,
    );
    assert_error(
        &get("/plot/trajectory.svg?j=0.3&h=0.05&periods=500").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("periods"),
    );
    // The regimes diagram uses neither `alpha` nor `n`, but they are still
    // checked (schemathesis: `alpha=2e282` used to draw the diagram).
    assert_error(
        &get("/plot/map.svg?quantity=regimes&alpha=2e282").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("alpha"),
    );
    assert_error(
        &get("/plot/map.svg?quantity=regimes&n=-1").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "out_of_range",
        Some("n"),
    );
    assert_error(
        &get("/plot/bloom.svg?p=1&precession_deg=40").await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "unreachable_target",
        Some("p"),
    );
}
