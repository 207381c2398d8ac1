//! What holds for every operation of the OpenAPI document, added in one
//! place: no credentials (`security: []`), the `x-request-id` header (on
//! every response a shared cache may not store), `Retry-After` on the 503s, and a `default` error response for the
//! statuses an operation does not list (404, 405, 413, 500, …).

use utoipa::openapi::content::ContentBuilder;
use utoipa::openapi::header::Header;
use utoipa::openapi::schema::{ObjectBuilder, Ref, SchemaType, Type};
use utoipa::openapi::{OpenApi, RefOr, Response};

/// The document's conventions (a utoipa modifier).
pub struct ResponseConventions;

fn header(schema_type: Type, description: &str) -> Header {
    let mut header = Header::new(
        ObjectBuilder::new()
            .schema_type(SchemaType::Type(schema_type))
            .build(),
    );
    header.description = Some(description.to_owned());
    header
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
            "Any other error: `not_found` (404), `method_not_allowed` (405, with `Allow`), `payload_too_large` (413), `unsupported_media_type` (415), `internal` (500), `timeout` or `overloaded` (503); always the JSON error body.",
        );
        default.content.insert(
            "application/json".to_owned(),
            RefOr::T(
                ContentBuilder::new()
                    .schema(Some(Ref::from_schema_name("ErrorBody")))
                    .build(),
            ),
        );
        for item in openapi.paths.paths.values_mut() {
            for operation in [item.get.as_mut(), item.post.as_mut()]
                .into_iter()
                .flatten()
            {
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
