//! The media types the service reads and writes, once: their names, their
//! `Content-Type`, and which encodings each kind of answer is offered in.
//! How a request chooses one is [`crate::http::extract::negotiate`].

use crate::http::encode::csv;
use crate::http::encode::table::Table;
use crate::http::error::ApiError;
use axum::http::HeaderValue;
use serde::Deserialize;
use utoipa::ToSchema;

/// The Arrow IPC stream format's registered media type.
pub const ARROW_STREAM: &str = "application/vnd.apache.arrow.stream";

/// A media type an operation offers: its name, for negotiation and messages.
pub trait Media: Copy + PartialEq {
    /// The media type's name (its essence: type/subtype, no parameters).
    fn essence(self) -> &'static str;
    /// The `Content-Type` of an answer in this media type.
    fn content_type(self) -> HeaderValue;
}

/// `a, b or c`: the media types of `offered`, for messages.
pub fn list<M: Media>(offered: &[M]) -> String {
    let names: Vec<&str> = offered.iter().map(|e| e.essence()).collect();
    match names.split_last() {
        None => String::new(),
        Some((last, [])) => (*last).to_owned(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// An encoding of a column table: the answers of `POST /envelopes` and
/// `GET /map`, and the batch's body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// `application/json`.
    Json,
    /// `application/vnd.apache.arrow.stream`.
    Arrow,
}

impl Encoding {
    /// Every table encoding, JSON first (the default).
    pub const ALL: &'static [Encoding] = &[Encoding::Json, Encoding::Arrow];
}

impl Media for Encoding {
    fn essence(self) -> &'static str {
        match self {
            Encoding::Json => "application/json",
            Encoding::Arrow => ARROW_STREAM,
        }
    }

    fn content_type(self) -> HeaderValue {
        match self {
            Encoding::Json => HeaderValue::from_static("application/json"),
            Encoding::Arrow => HeaderValue::from_static(ARROW_STREAM),
        }
    }
}

/// An encoding of a trajectory's series (`/trajectory`). Its snake-case name
/// is the value of the `format` query parameter; every answer of
/// `TrajectoryResponse` in the document is offered in each encoding of
/// [`SeriesEncoding::ALL`] (`openapi::conventions`), so a new encoding is a
/// variant here and its writer in [`SeriesEncoding::encode`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
#[schema(description = "Output format.")]
pub enum SeriesEncoding {
    /// `application/json`: the series' columns and the envelope.
    Json,
    /// `text/csv`: a header row of column names, then one row per sample.
    Csv,
}

impl SeriesEncoding {
    /// Every series encoding, JSON first (the default).
    pub const ALL: &'static [SeriesEncoding] = &[SeriesEncoding::Json, SeriesEncoding::Csv];

    /// `series` in this encoding. JSON is the answer's own shape (the series
    /// beside the envelope), which `json` writes; every other encoding is of
    /// the table alone.
    pub fn encode(
        self,
        series: &Table,
        json: impl FnOnce(&Table) -> Result<Vec<u8>, ApiError>,
    ) -> Result<Vec<u8>, ApiError> {
        match self {
            SeriesEncoding::Json => json(series),
            SeriesEncoding::Csv => csv::encode(series).map_err(ApiError::internal),
        }
    }
}

impl Media for SeriesEncoding {
    fn essence(self) -> &'static str {
        match self {
            SeriesEncoding::Json => "application/json",
            SeriesEncoding::Csv => "text/csv",
        }
    }

    fn content_type(self) -> HeaderValue {
        match self {
            SeriesEncoding::Json => HeaderValue::from_static("application/json"),
            SeriesEncoding::Csv => HeaderValue::from_static("text/csv; charset=utf-8"),
        }
    }
}
