//! The OpenAPI 3.1 document: its base (info, server, tags) here, what every
//! operation shares in [`conventions`], the refusals several operations
//! share in [`refusals`]; the operations come from the route table.

pub(crate) mod conventions;
pub(crate) mod refusals;
pub(crate) mod v3_0;

use crate::http::settings::Settings;
use utoipa::openapi::schema::Schema;
use utoipa::OpenApi;

#[derive(OpenApi)]
#[openapi(
    servers((url = ".", description = "The service that serves this document (relative to the document's URL, so that a service under a path prefix is called under it)")),
    info(
        title = "swinging-spring",
        description = "Pulsation and precession of the resonant swinging spring (elastic pendulum at 2:1 resonance), computed exactly from the invariants of the three-wave equations after Lynch & Houghton, *Pulsation and precession of the resonant swinging spring*. Equation labels such as (dphi) refer to that paper.",
        license(name = "MIT", identifier = "MIT")
    ),
    tags(
        (name = "envelope", description = "Envelope of a state: roots, pulsation, period, precession, regime"),
        (name = "precession", description = "Exact precession angle and the paper's approximations"),
        (name = "inverse", description = "Initial conditions for a prescribed pulsation and precession"),
        (name = "map", description = "Grids over the accessible domain: the data of the paper's contour figures"),
        (name = "plot", description = "The paper's pictures as SVG"),
        (name = "trajectory", description = "Time series of the amplitudes and of the bob: analytic, numerical, cubic and full models"),
        (name = "health", description = "Liveness and readiness probes"),
    )
)]
pub(crate) struct ApiDoc;

/// The OpenAPI 3.1 document of the service with the default settings (the
/// committed `openapi/openapi.json`).
pub fn openapi() -> utoipa::openapi::OpenApi {
    with_settings(
        crate::http::router::routes_and_document().2,
        &Settings::default(),
    )
}

/// Where the document states the sample limit of a trajectory: a schema's
/// property, its `maximum` (a number) or `maxItems` (an array); and every
/// query parameter called [`SAMPLES_PARAMETER`], whichever GET form has it.
const SAMPLE_LIMITS: [(&str, &str); 3] = [
    ("TrajectoryAtTimes", "times"),
    ("TrajectoryUntilTime", "samples"),
    ("TrajectoryOverPeriods", "samples"),
];

/// The query parameter of a trajectory's GET forms that counts samples.
const SAMPLES_PARAMETER: &str = "samples";

/// Set the limit a schema states to `limit`: its `maximum` (a number),
/// its `maxItems` (an array). Whether it stated one.
fn set_limit(schema: &mut utoipa::openapi::RefOr<Schema>, limit: u64) -> bool {
    let limit = usize::try_from(limit).unwrap_or(usize::MAX);
    match schema {
        utoipa::openapi::RefOr::T(Schema::Object(object)) if object.maximum.is_some() => {
            object.maximum = Some(utoipa::Number::UInt(limit));
            true
        }
        utoipa::openapi::RefOr::T(Schema::Array(array)) if array.max_items.is_some() => {
            array.max_items = Some(limit);
            true
        }
        _ => false,
    }
}

/// A document rendered once, served as its bytes (each request shares them:
/// no request allocates a copy of the document).
pub(crate) fn served<S: Clone + Send + Sync + 'static>(
    json: String,
) -> axum::routing::MethodRouter<S> {
    let body = bytes::Bytes::from(json);
    axum::routing::get(move || {
        let body = body.clone();
        async move {
            (
                [(
                    axum::http::header::CONTENT_TYPE,
                    axum::http::HeaderValue::from_static("application/json"),
                )],
                body,
            )
        }
    })
}

/// The document as an app built from `settings` serves it: the limits its
/// schemas state are the running ones (`--max-samples 5` documents
/// `maximum: 5`), not the defaults the schemas are written with.
pub fn with_settings(
    mut document: utoipa::openapi::OpenApi,
    settings: &Settings,
) -> utoipa::openapi::OpenApi {
    let limit = settings.max_samples;
    if let Some(components) = document.components.as_mut() {
        for (schema, property) in SAMPLE_LIMITS {
            if let Some(utoipa::openapi::RefOr::T(Schema::Object(object))) =
                components.schemas.get_mut(schema)
            {
                if let Some(property) = object.properties.get_mut(property) {
                    set_limit(property, limit);
                }
            }
        }
    }
    let operations = document
        .paths
        .paths
        .values_mut()
        .flat_map(|item| [item.get.as_mut(), item.post.as_mut()])
        .flatten();
    for parameter in operations
        .filter_map(|operation| operation.parameters.as_mut())
        .flatten()
    {
        if let utoipa::openapi::RefOr::T(parameter) = parameter {
            if parameter.name == SAMPLES_PARAMETER {
                if let Some(schema) = parameter.schema.as_mut() {
                    set_limit(schema, limit);
                }
            }
        }
    }
    document
}

/// The OpenAPI document as pretty JSON (the committed `openapi/openapi.json`).
pub fn openapi_json() -> String {
    openapi()
        .to_pretty_json()
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The limit each place states, in the document as JSON.
    fn limits(document: &utoipa::openapi::OpenApi) -> Vec<Option<serde_json::Value>> {
        let value = serde_json::to_value(document).expect("JSON");
        let mut found: Vec<Option<serde_json::Value>> = SAMPLE_LIMITS
            .iter()
            .map(|(schema, property)| {
                let p = &value["components"]["schemas"][schema]["properties"][property];
                p.get("maximum").or(p.get("maxItems")).cloned()
            })
            .collect();
        let parameters = value["paths"]
            .as_object()
            .expect("paths")
            .values()
            .flat_map(|item| item.as_object().expect("item").values())
            .filter_map(|operation| operation["parameters"].as_array())
            .flatten()
            .filter(|p| p["name"] == SAMPLES_PARAMETER);
        found.extend(parameters.map(|p| p["schema"].get("maximum").cloned()));
        found
    }

    /// Every place that states the sample limit exists in the document, and
    /// follows the settings.
    #[test]
    fn the_sample_limit_follows_the_settings() {
        let settings = Settings {
            max_samples: 5,
            ..Settings::default()
        };
        let served = with_settings(openapi(), &settings);
        // The three schemas' keys and `GET /trajectory`'s parameter.
        assert_eq!(limits(&served), vec![Some(serde_json::json!(5)); 4]);
        let default = Settings::default().max_samples;
        assert_eq!(
            limits(&openapi()),
            vec![Some(serde_json::json!(default)); 4]
        );
    }
}
