//! What holds for every operation of the OpenAPI document, added in one
//! place: no credentials (`security: []`), the `x-request-id` header (on
//! every response a shared cache may not store), `Retry-After` on the 503s, and a `default` error response for the
//! statuses an operation does not list (404, 405, 413, 500, …).
//!
//! And the caching of GET answers (`middleware/caching.rs`): on every GET
//! whose 200 may be cached — all of them but the probes (tag `health`),
//! which answer `Cache-Control: no-store` — the 200's `ETag`,
//! `Cache-Control` and `Vary` headers, the optional `If-None-Match` request
//! header, and the `304 Not Modified` it may answer, without a body. `Vary`
//! names `accept` only where a handler negotiates the representation by
//! `Accept` ([`NEGOTIATED_BY_ACCEPT`]), `accept-encoding` wherever the body
//! may be compressed, and `origin` with a list of CORS origins.
//!
//! And the encodings of a trajectory: every 200 whose JSON is a
//! `TrajectoryResponse` is offered in each encoding of `SeriesEncoding::ALL`
//! (`encode/media.rs`), the others as text, so the operations list them from
//! one place.

use crate::http::encode::media::{Media, SeriesEncoding};
use crate::http::settings::DEFAULT_CACHE_MAX_AGE_S;
use utoipa::openapi::content::ContentBuilder;
use utoipa::openapi::header::Header;
use utoipa::openapi::path::{Operation, ParameterBuilder, ParameterIn};
use utoipa::openapi::schema::{ObjectBuilder, Ref, SchemaType, Type};
use utoipa::openapi::{OpenApi, RefOr, Required, Response};

/// The document's conventions (a utoipa modifier).
pub struct ResponseConventions;

/// The tag of the probes, whose answers are `no-store` (`routes/health.rs`):
/// never tagged, never revalidated.
const NO_STORE_TAG: &str = "health";

/// The GET operations whose representation is chosen by `Accept` (and which
/// send `Vary: accept`): `GET /map`, JSON or Arrow (`routes/map.rs`), and
/// `GET /trajectory`, JSON or CSV when no `format` parameter names one
/// (`routes/trajectory/`).
const NEGOTIATED_BY_ACCEPT: &[&str] = &["get_map", "get_trajectory"];

fn header(schema_type: Type, description: &str) -> Header {
    let mut header = Header::new(
        ObjectBuilder::new()
            .schema_type(SchemaType::Type(schema_type))
            .build(),
    );
    header.description = Some(description.to_owned());
    header
}

/// A string header always sent with the response, of the given pattern.
fn required_header(pattern: &str, description: &str) -> Header {
    let mut header = Header::new(
        ObjectBuilder::new()
            .schema_type(SchemaType::Type(Type::String))
            .pattern(Some(pattern))
            .build(),
    );
    header.description = Some(description.to_owned());
    // The Header Object's `required`, which utoipa's `Header` has no field for.
    header.extensions = Some([("required", true)].into_iter().collect());
    header
}

/// Whether the operation's 200 may be cached: a GET, not a probe.
/// The schema of a trajectory answer's JSON (`routes/trajectory/`).
const SERIES_ANSWER: &str = "#/components/schemas/TrajectoryResponse";

/// A 200 whose JSON is a [`SERIES_ANSWER`] gets every other
/// [`SeriesEncoding`] as a text content.
fn offer_series_encodings(operation: &mut Operation) {
    let Some(RefOr::T(ok)) = operation.responses.responses.get_mut("200") else {
        return;
    };
    let is_series = ok.content.get("application/json").is_some_and(|json| {
        matches!(json, RefOr::T(json)
            if matches!(&json.schema, Some(RefOr::Ref(r)) if r.ref_location == SERIES_ANSWER))
    });
    if !is_series {
        return;
    }
    for encoding in SeriesEncoding::ALL {
        ok.content
            .entry(encoding.essence().to_owned())
            .or_insert_with(|| {
                RefOr::T(
                    ContentBuilder::new()
                        .schema(Some(
                            ObjectBuilder::new()
                                .schema_type(SchemaType::Type(Type::String))
                                .build(),
                        ))
                        .build(),
                )
            });
    }
}

fn cacheable(operation: &Operation) -> bool {
    !operation
        .tags
        .as_ref()
        .is_some_and(|tags| tags.iter().any(|t| t == NO_STORE_TAG))
}

/// The validators and caching headers of a cacheable GET's 200 and 304.
struct Caching {
    etag: Header,
    cache_control: Header,
    vary: Header,
    vary_accept: Header,
    if_none_match: utoipa::openapi::path::Parameter,
}

impl Caching {
    fn new() -> Self {
        let vary = |accept: &str| {
            header(
                Type::String,
                &format!(
                    "The request headers the answer varies by, in one line: {accept}`accept-encoding` whenever the body may be compressed (gzip for a client that accepts it; an identity body names it too), and `origin` when the service allows a list of CORS origins (`--cors-origins`) rather than any."
                ),
            )
        };
        Caching {
            etag: required_header(
                "^\"[0-9a-f]{32}(-[a-z]+)?\"$",
                "A strong tag of the bytes of this representation: 128 bits of XXH3 in hex, in quotes, with `-gzip` inside the quotes when the body is compressed (each content coding has its own tag). Send it back in `If-None-Match` to revalidate.",
            ),
            cache_control: required_header(
                "^public, max-age=[0-9]+$",
                &format!(
                    "`public, max-age=N`: browsers and shared caches may keep the answer for N seconds, the service's configured cache max age (`--cache-max-age-s`, default {DEFAULT_CACHE_MAX_AGE_S}); every GET answer is a function of its URL."
                ),
            ),
            vary: vary(""),
            vary_accept: vary("`accept` (the representation is chosen by `Accept`), "),
            if_none_match: ParameterBuilder::new()
                .name("If-None-Match")
                .parameter_in(ParameterIn::Header)
                .required(Required::False)
                .description(Some(
                    "Entity tags of representations the client holds (or `*`): when one names the current `ETag` (weak comparison), the answer is `304 Not Modified` without a body.",
                ))
                .schema(Some(
                    ObjectBuilder::new()
                        .schema_type(SchemaType::Type(Type::String))
                        .build(),
                ))
                .build(),
        }
    }

    /// The 200's headers, the `If-None-Match` parameter and the 304 of a
    /// cacheable GET.
    fn apply(&self, operation: &mut Operation) {
        let vary = if operation
            .operation_id
            .as_deref()
            .is_some_and(|id| NEGOTIATED_BY_ACCEPT.contains(&id))
        {
            &self.vary_accept
        } else {
            &self.vary
        };
        let validators = [
            ("ETag", &self.etag),
            ("Cache-Control", &self.cache_control),
            ("Vary", vary),
        ];
        let responses = &mut operation.responses.responses;
        if let Some(RefOr::T(ok)) = responses.get_mut("200") {
            for (name, header) in validators {
                ok.headers.insert(name.to_owned(), RefOr::T(header.clone()));
            }
        }
        let mut not_modified = Response::new(
            "Not Modified: `If-None-Match` named the current `ETag`; no body. The 200's validators and caching headers come with it.",
        );
        for (name, header) in validators {
            not_modified
                .headers
                .insert(name.to_owned(), RefOr::T(header.clone()));
        }
        responses.insert("304".to_owned(), RefOr::T(not_modified));
        operation
            .parameters
            .get_or_insert_with(Vec::new)
            .push(RefOr::T(self.if_none_match.clone()));
    }
}

impl utoipa::Modify for ResponseConventions {
    fn modify(&self, openapi: &mut OpenApi) {
        // The service is public and keeps no secrets (SECURITY.md).
        openapi.security = Some(Vec::new());
        let request_id = header(
            Type::String,
            "The request's id (a UUID, or the one the client sent): also in the service's log line of the request. Not sent with an answer shared caches may store (`Cache-Control: public`, the 200 and 304 answers of GETs), which a cache would replay to every visitor.",
        );
        let retry_after = header(
            Type::Integer,
            "Seconds to wait before retrying; sent with `overloaded` (load shedding) and `draining` (shutting down), not with `timeout`.",
        );
        let mut default = Response::new(
            "Any other error: `not_found` (404), `method_not_allowed` (405, with `Allow`), `payload_too_large` (413), `unsupported_media_type` (415), `uri_too_long` (414) and `head_too_large` (431) or `bad_request` (400) for a head that cannot be parsed, `internal` (500), `timeout` or `overloaded` (503); always the JSON error body.",
        );
        default.content.insert(
            "application/json".to_owned(),
            RefOr::T(
                ContentBuilder::new()
                    .schema(Some(Ref::from_schema_name("ErrorBody")))
                    .build(),
            ),
        );
        let caching = Caching::new();
        for item in openapi.paths.paths.values_mut() {
            if let Some(get) = item.get.as_mut().filter(|get| cacheable(get)) {
                caching.apply(get);
            }
            for operation in [item.get.as_mut(), item.post.as_mut()]
                .into_iter()
                .flatten()
            {
                offer_series_encodings(operation);
                let responses = &mut operation.responses.responses;
                responses
                    .entry("default".to_owned())
                    .or_insert_with(|| RefOr::T(default.clone()));
                for (status, response) in responses.iter_mut() {
                    if let RefOr::T(response) = response {
                        response
                            .headers
                            .insert("x-request-id".to_owned(), RefOr::T(request_id.clone()));
                        if status == "503" {
                            response
                                .headers
                                .insert("Retry-After".to_owned(), RefOr::T(retry_after.clone()));
                        }
                    }
                }
            }
        }
    }
}
