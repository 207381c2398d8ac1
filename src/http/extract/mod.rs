//! Extractors whose rejections use the service's JSON error body.

pub mod body;
pub mod negotiate;
pub mod underflow;

use crate::http::error::code::ErrorCode;
use crate::http::error::ApiError;
use axum::extract::{FromRequest, FromRequestParts, Request};
use axum::http::request::Parts;
use axum::http::{header, StatusCode};
use serde::de::DeserializeOwned;

/// A JSON body. Wrong content type: 415; body over the limit: 413; not JSON:
/// 400 `malformed_json`; JSON of the wrong shape (missing or unknown field,
/// wrong type, number out of range): 422 `invalid_body` naming the field.
pub struct ApiJson<T>(pub T);

impl<T, S> FromRequest<S> for ApiJson<T>
where
    T: DeserializeOwned,
    S: Send + Sync,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        let is_json = req
            .headers()
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.parse::<mime::Mime>().ok())
            .is_some_and(|m| {
                m.type_() == mime::APPLICATION
                    && (m.subtype() == mime::JSON || m.suffix() == Some(mime::JSON))
            });
        if !is_json {
            return Err(ApiError::new(
                ErrorCode::UnsupportedMediaType,
                "expected Content-Type: application/json",
            ));
        }
        let bytes = bytes::Bytes::from_request(req, state)
            .await
            .map_err(|rejection| {
                let status = rejection.status();
                if status == StatusCode::PAYLOAD_TOO_LARGE {
                    ApiError::from_status(status)
                } else {
                    ApiError::new(ErrorCode::BadRequest, rejection.body_text())
                }
            })?;
        let value = from_json_slice(&bytes)?;
        Ok(ApiJson(value))
    }
}

/// A JSON body already read, as `T`: not JSON, 400 `malformed_json`; JSON of
/// the wrong shape, 422 `invalid_body` naming the field; a number too small
/// to read ([`underflow`]), 422 `out_of_range` naming it.
pub fn from_json_slice<'a, T: serde::Deserialize<'a>>(bytes: &'a [u8]) -> Result<T, ApiError> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        use serde_json::error::Category;
        match inner.classify() {
            Category::Syntax | Category::Eof | Category::Io => malformed(&inner),
            Category::Data => {
                let message = inner.to_string();
                let err = ApiError::new(
                    ErrorCode::InvalidBody,
                    format!("request body does not match the schema: {message}"),
                );
                match field_of(&path, &message) {
                    Some(field) => err.with_field(field),
                    None => err,
                }
            }
        }
    })?;
    de.end().map_err(|e| malformed(&e))?;
    underflow::json(bytes)?;
    Ok(value)
}

fn malformed(e: &serde_json::Error) -> ApiError {
    ApiError::new(
        ErrorCode::MalformedJson,
        format!("request body is not valid JSON: {e}"),
    )
}

/// Query parameters. Missing, unknown or non-numeric parameters: 400
/// `invalid_query`.
pub struct ApiQuery<T>(pub T);

impl<T, S> FromRequestParts<S> for ApiQuery<T>
where
    T: DeserializeOwned,
    S: Send + Sync,
{
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _state: &S) -> Result<Self, Self::Rejection> {
        parse_query(parts.uri.query().unwrap_or("")).map(ApiQuery)
    }
}

/// A query string (without the `?`) as `T`: the decoder behind [`ApiQuery`],
/// public for the fuzz targets. Missing, unknown or non-numeric parameters:
/// 400 `invalid_query` naming the parameter; a number too small to read
/// ([`underflow`]), 422 `out_of_range` naming it.
pub fn parse_query<T: DeserializeOwned>(query: &str) -> Result<T, ApiError> {
    let de = serde_urlencoded::Deserializer::new(form_urlencoded::parse(query.as_bytes()));
    let value = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let message = e.into_inner().to_string();
        let err = ApiError::new(
            ErrorCode::InvalidQuery,
            format!("invalid query string: {message}"),
        );
        match field_of(&path, &message) {
            Some(field) => err.with_field(field),
            None => err,
        }
    })?;
    underflow::query(query)?;
    Ok(value)
}

/// The field a deserialisation error is about: the path where it occurred,
/// extended by the field that serde names for a missing, unknown or
/// duplicate field (serde reports those at the enclosing object, whose path
/// is `.` at the top level).
fn field_of(path: &str, message: &str) -> Option<String> {
    let named = ["missing field `", "unknown field `", "duplicate field `"]
        .iter()
        .find_map(|prefix| message.strip_prefix(prefix))
        .and_then(|rest| rest.split('`').next())
        .filter(|name| !name.is_empty());
    let enclosing = (path != "." && !path.is_empty()).then_some(path);
    match (enclosing, named) {
        (Some(p), Some(name)) if !p.ends_with(name) => Some(format!("{p}.{name}")),
        (Some(p), _) => Some(p.to_owned()),
        (None, Some(name)) => Some(name.to_owned()),
        (None, None) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::field_of;

    #[test]
    fn fields_named_by_serde_are_joined_to_the_path() {
        assert_eq!(field_of(".", "missing field `h`").as_deref(), Some("h"));
        assert_eq!(
            field_of("invariants", "missing field `h`").as_deref(),
            Some("invariants.h")
        );
        assert_eq!(
            field_of("invariants.k", "unknown field `k`, expected one of `n`").as_deref(),
            Some("invariants.k")
        );
        assert_eq!(
            field_of(".", "unknown field `x`, expected one of `n`, `j`").as_deref(),
            Some("x")
        );
        assert_eq!(field_of("n", "invalid float literal").as_deref(), Some("n"));
        assert_eq!(field_of(".", "data did not match any variant"), None);
    }
}
