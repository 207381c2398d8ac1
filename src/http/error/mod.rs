//! The one error type of the HTTP layer and its JSON body, used for every
//! non-2xx response (extractor rejections, validation, 404/405/413/415, timeouts,
//! panics).

pub mod code;
pub mod from_solver;
pub mod numbers;

pub use crate::http::error::code::ErrorCode;
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use utoipa::ToSchema;

/// Body of every error response.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(example = json!({"error": {"code": "outside_accessible_domain", "field": "invariants.h", "message": "h = 0.2 exceeds h_max(n=1, j=0.5) = 0.09931: |h| ≤ h_max is required"}}))]
pub struct ErrorBody {
    /// What went wrong.
    pub error: ErrorDetail,
}

/// What went wrong, for programs (`code`, `field`) and for people (`message`).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ErrorDetail {
    /// Stable machine-readable code (the list in its schema).
    pub code: ErrorCode,
    /// The offending input, as a dotted path (`invariants.h`, `amplitudes.a.re`,
    /// or a query parameter name); `null` when no single field is to blame
    /// (the message then names the inputs). Never empty.
    #[schema(required = true, value_type = Option<String>)]
    pub field: Option<Field>,
    /// Human-readable explanation, naming the value and the bound.
    pub message: String,
    /// Machine-readable particulars, when there are any (e.g. the offending
    /// `h` and `h_max` of an approximate inverse outside the domain).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<std::collections::HashMap<String, serde_json::Value>>)]
    pub details: Option<serde_json::Value>,
}

/// The name, or dotted path, of the input an error is about: never empty, as
/// only [`Field::new`] builds one.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(transparent)]
pub struct Field(String);

impl Field {
    /// `name` as a field, or `None` if it is empty (no input named).
    pub fn new(name: impl Into<String>) -> Option<Field> {
        let name = name.into();
        (!name.is_empty()).then_some(Field(name))
    }
}

impl std::ops::Deref for Field {
    type Target = str;

    fn deref(&self) -> &str {
        &self.0
    }
}

/// The keys of request bodies that hold an object, not a value: a GET form
/// has no parameter of that name.
const BODY_OBJECTS: [&str; 5] = ["state", "invariants", "amplitudes", "pendulum", "spring"];

/// An error answered as JSON with a status code.
#[derive(Debug, Clone)]
pub struct ApiError {
    /// HTTP status.
    pub status: StatusCode,
    /// See [`ErrorDetail::code`].
    pub code: ErrorCode,
    /// See [`ErrorDetail::field`].
    pub field: Option<Field>,
    /// See [`ErrorDetail::message`].
    pub message: String,
    /// See [`ErrorDetail::details`].
    pub details: Option<serde_json::Value>,
    /// Seconds for a `Retry-After` header (load shedding).
    pub retry_after_s: Option<u32>,
}

impl ApiError {
    /// A new error, with the status of its code; the message's numbers at
    /// most 17 significant digits ([`numbers::shortened`]).
    pub fn new(code: ErrorCode, message: impl Into<String>) -> Self {
        ApiError {
            status: code.status(),
            code,
            field: None,
            message: numbers::shortened(message.into()),
            details: None,
            retry_after_s: None,
        }
    }

    /// Ask the client to retry after `seconds` (a `Retry-After` header).
    pub fn with_retry_after(mut self, seconds: u32) -> Self {
        self.retry_after_s = Some(seconds);
        self
    }

    /// Attach machine-readable particulars.
    pub fn with_details(mut self, details: serde_json::Value) -> Self {
        self.details = Some(details);
        self
    }

    /// Attach the offending field, a non-empty name (an empty one, a bug of
    /// the caller, leaves the error without a field).
    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        let field = Field::new(field);
        debug_assert!(field.is_some(), "an error's field named by an empty name");
        self.field = field;
        self
    }

    /// 500: a bug. The message is logged, the client gets a generic one.
    pub fn internal(detail: impl std::fmt::Display) -> Self {
        tracing::error!(%detail, "internal error");
        ApiError::new(
            ErrorCode::Internal,
            "internal error: this is a bug of the service; the request id is in the x-request-id header",
        )
    }

    /// This error of a body a query stands for (the GET forms of
    /// `/trajectory` and `/inverse`), its field named as the query parameter:
    /// the last part of the body's path (`state.invariants.n` is `n`).
    /// An error of a whole object of the body (`pendulum`: the bob's
    /// amplitudes out of range) names no single parameter, so no field.
    pub fn named_by_query_parameter(mut self) -> Self {
        self.field = self.field.and_then(|field| match field.rsplit_once('.') {
            Some((_, last)) => Some(Field::new(last).unwrap_or(field)),
            None if BODY_OBJECTS.contains(&&*field) => None,
            None => Some(field),
        });
        self
    }

    /// The default error for a bare status code (used to give framework
    /// responses the same JSON body).
    pub fn from_status(status: StatusCode) -> Self {
        let (code, message) = match status {
            StatusCode::NOT_FOUND => (ErrorCode::NotFound, "no such resource; see /openapi.json"),
            StatusCode::METHOD_NOT_ALLOWED => (
                ErrorCode::MethodNotAllowed,
                "method not allowed on this resource; see the Allow header",
            ),
            StatusCode::PAYLOAD_TOO_LARGE => (
                ErrorCode::PayloadTooLarge,
                "request body exceeds the configured limit",
            ),
            StatusCode::UNSUPPORTED_MEDIA_TYPE => (
                ErrorCode::UnsupportedMediaType,
                "expected Content-Type: application/json",
            ),
            StatusCode::REQUEST_TIMEOUT | StatusCode::SERVICE_UNAVAILABLE => (
                ErrorCode::Timeout,
                "the request did not complete within the configured time limit",
            ),
            s if s.is_server_error() => (ErrorCode::Internal, "internal error"),
            _ => (ErrorCode::BadRequest, "bad request"),
        };
        // The framework's status stays (e.g. 408 answered as `timeout`).
        ApiError {
            status,
            ..ApiError::new(code, message)
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = ErrorBody {
            error: ErrorDetail {
                code: self.code,
                field: self.field,
                message: self.message,
                details: self.details,
            },
        };
        let mut response = (self.status, axum::Json(body)).into_response();
        if let Some(seconds) = self.retry_after_s {
            response
                .headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from(seconds));
        }
        response
    }
}

/// Middleware: give any error response that is not already JSON (405 and 413
/// from the framework and tower-http layers, timeouts, panics) the JSON
/// error body, keeping its status and headers such as `Allow`.
pub async fn json_error_bodies<B>(response: axum::http::Response<B>) -> Response
where
    B: http_body::Body<Data = bytes::Bytes> + Send + 'static,
    B::Error: Into<axum::BoxError>,
{
    let status = response.status();
    let is_json = response
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(b"application/json"));
    if !(status.is_client_error() || status.is_server_error()) || is_json {
        return response.map(axum::body::Body::new);
    }
    // The original's status and headers (its `Allow`, `Retry-After`, …) with
    // the JSON body of that status in place of its own.
    let (mut parts, _) = response.into_parts();
    parts.headers.remove(header::CONTENT_LENGTH);
    parts.headers.insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    );
    let body = ApiError::from_status(status).into_response().into_body();
    Response::from_parts(parts, body)
}

/// Fallback for unknown paths: 404 with the JSON body.
pub async fn not_found() -> ApiError {
    ApiError::from_status(StatusCode::NOT_FOUND)
}
