//! `POST /envelopes`: the envelopes of many states in one request, as columns
//! (JSON, or an Arrow IPC stream, in and out).

use crate::http::encode::arrow;
use crate::http::encode::arrow::ArrowStream;
use crate::http::encode::media::{Encoding, Media};
use crate::http::encode::size;
use crate::http::encode::table::{Column, Table, Values};
use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::body::BudgetedBody;
use crate::http::extract::negotiate::{AnswerEncoding, BodyEncoding};
use crate::http::extract::ApiQuery;
use crate::http::openapi::refusals::{QueryRejections, Unavailable};
use crate::http::runtime::budget::Reservation;
use crate::http::runtime::large_response::{respond, Caching, Rendered};
use crate::http::state::AppState;
use crate::http::wire::parse_alpha;
use crate::http::wire::regime::RegimeOut;
use crate::solver::batch::{self, Batch, Quantity, StateColumns};
use crate::solver::Alpha;
use axum::extract::State;
use axum::response::Response;
use rayon::prelude::*;
use serde::{Deserialize, Deserializer, Serialize};
use serde_json::value::RawValue;
use std::collections::BTreeMap;
use utoipa::{IntoParams, ToSchema};

/// An output column of `POST /envelopes` (the names of `/envelope`'s answer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum EnvelopeField {
    /// `N` (from amplitudes: computed).
    N,
    /// `J`.
    J,
    /// `H`.
    H,
    /// `h_max(n, j)`.
    HMax,
    /// `C1²`.
    C1Sq,
    /// `C2²`, the maximum of `|C|²`.
    C2Sq,
    /// `C3²`, the minimum of `|C|²`.
    C3Sq,
    /// `P`, eq. (Pana).
    P,
    /// `P`, eq. (Papprox).
    PApprox,
    /// `T`, eq. (Period-T); `null` at the homoclinic point.
    Period,
    /// `2π/T`.
    Frequency,
    /// `ω_P`, eq. (pulsefreq).
    EpFrequency,
    /// `Δφ`, eq. (dphi), radians.
    PrecessionRad,
    /// `Δφ` in degrees.
    PrecessionDeg,
    /// `Δφ/T`.
    PrecessionRate,
    /// `m = k²`.
    M,
    /// `K(k)`; `null` at the homoclinic point.
    KComplete,
    /// The regime (Fig. QED), a string.
    Regime,
    /// eq. (DulCush), radians.
    DgcRad,
    /// eq. (Altform), radians.
    AlternativeRad,
    /// eq. (Optform) with `alpha`, radians.
    OptimalRad,
    /// eq. (delphiEP), radians; `null` at `h = 0`.
    EllipticParabolicRad,
    /// Appendix C, radians.
    AppendixCRad,
}

impl EnvelopeField {
    /// The columns answered when `fields` is not given.
    pub const CORE: [EnvelopeField; 4] = [
        EnvelopeField::P,
        EnvelopeField::Period,
        EnvelopeField::PrecessionRad,
        EnvelopeField::Regime,
    ];

    /// The field's name in both encodings.
    pub fn name(self) -> &'static str {
        match self {
            EnvelopeField::N => "n",
            EnvelopeField::J => "j",
            EnvelopeField::H => "h",
            EnvelopeField::HMax => "h_max",
            EnvelopeField::C1Sq => "c1_sq",
            EnvelopeField::C2Sq => "c2_sq",
            EnvelopeField::C3Sq => "c3_sq",
            EnvelopeField::P => "p",
            EnvelopeField::PApprox => "p_approx",
            EnvelopeField::Period => "period",
            EnvelopeField::Frequency => "frequency",
            EnvelopeField::EpFrequency => "ep_frequency",
            EnvelopeField::PrecessionRad => "precession_rad",
            EnvelopeField::PrecessionDeg => "precession_deg",
            EnvelopeField::PrecessionRate => "precession_rate",
            EnvelopeField::M => "m",
            EnvelopeField::KComplete => "k_complete",
            EnvelopeField::Regime => "regime",
            EnvelopeField::DgcRad => "dgc_rad",
            EnvelopeField::AlternativeRad => "alternative_rad",
            EnvelopeField::OptimalRad => "optimal_rad",
            EnvelopeField::EllipticParabolicRad => "elliptic_parabolic_rad",
            EnvelopeField::AppendixCRad => "appendix_c_rad",
        }
    }

    /// The solver's quantity behind the field (degrees are radians,
    /// converted here as `/envelope` does).
    fn quantity(self) -> Quantity {
        match self {
            EnvelopeField::N => Quantity::N,
            EnvelopeField::J => Quantity::J,
            EnvelopeField::H => Quantity::H,
            EnvelopeField::HMax => Quantity::HMax,
            EnvelopeField::C1Sq => Quantity::C1Sq,
            EnvelopeField::C2Sq => Quantity::C2Sq,
            EnvelopeField::C3Sq => Quantity::C3Sq,
            EnvelopeField::P => Quantity::P,
            EnvelopeField::PApprox => Quantity::PApprox,
            EnvelopeField::Period => Quantity::Period,
            EnvelopeField::Frequency => Quantity::Frequency,
            EnvelopeField::EpFrequency => Quantity::EpFrequency,
            EnvelopeField::PrecessionRad | EnvelopeField::PrecessionDeg => Quantity::PrecessionRad,
            EnvelopeField::PrecessionRate => Quantity::PrecessionRate,
            EnvelopeField::M => Quantity::M,
            EnvelopeField::KComplete => Quantity::KComplete,
            EnvelopeField::Regime => Quantity::Regime,
            EnvelopeField::DgcRad => Quantity::Dgc,
            EnvelopeField::AlternativeRad => Quantity::Alternative,
            EnvelopeField::OptimalRad => Quantity::Optimal,
            EnvelopeField::EllipticParabolicRad => Quantity::EllipticParabolic,
            EnvelopeField::AppendixCRad => Quantity::AppendixC,
        }
    }

    /// The field of a name, as the query's `fields` lists it.
    fn parse(name: &str) -> Option<EnvelopeField> {
        serde_json::from_value(serde_json::Value::String(name.to_string())).ok()
    }
}

/// The state columns of the invariants form.
const INVARIANT_COLUMNS: [&str; 3] = ["n", "j", "h"];
/// The state columns of the amplitudes form.
const AMPLITUDE_COLUMNS: [&str; 6] = ["a_re", "a_im", "b_re", "b_im", "c_re", "c_im"];

/// Query of `POST /envelopes`: the options, for either body encoding (an
/// Arrow body is only a table).
#[derive(Debug, Clone, Default, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct EnvelopesQuery {
    /// `α ∈ [0, 1]` of (Optform) and (Papprox); default 0.458. Not with the
    /// body's `alpha`.
    #[param(minimum = 0.0, maximum = 1.0, example = 0.458)]
    pub alpha: Option<f64>,
    /// The output columns, comma-separated (`p,period,precession_rad,regime`
    /// when absent; the names of `EnvelopeField`). Not with the body's `fields`.
    #[param(value_type = Option<Vec<EnvelopeField>>, style = Form, explode = false)]
    #[param(example = json!(["p", "period", "precession_rad", "regime", "h_max"]))]
    pub fields: Option<String>,
}

/// The JSON body as the service reads it: every column of both forms
/// optional (a body with neither or both gets the service's own message),
/// each column kept as its JSON text (borrowed from the body) until
/// [`json_column`] reads it into numbers, `null` in a column read as NaN
/// (refused for its row as `not_finite`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvelopesRequest<'a> {
    #[serde(default, borrow, deserialize_with = "raw_column")]
    n: Option<&'a RawValue>,
    #[serde(default, borrow, deserialize_with = "raw_column")]
    j: Option<&'a RawValue>,
    #[serde(default, borrow, deserialize_with = "raw_column")]
    h: Option<&'a RawValue>,
    #[serde(default, borrow, deserialize_with = "raw_column")]
    a_re: Option<&'a RawValue>,
    #[serde(default, borrow, deserialize_with = "raw_column")]
    a_im: Option<&'a RawValue>,
    #[serde(default, borrow, deserialize_with = "raw_column")]
    b_re: Option<&'a RawValue>,
    #[serde(default, borrow, deserialize_with = "raw_column")]
    b_im: Option<&'a RawValue>,
    #[serde(default, borrow, deserialize_with = "raw_column")]
    c_re: Option<&'a RawValue>,
    #[serde(default, borrow, deserialize_with = "raw_column")]
    c_im: Option<&'a RawValue>,
    #[serde(default)]
    alpha: Option<f64>,
    #[serde(default)]
    fields: Option<Vec<EnvelopeField>>,
}

/// A present column's JSON text (`null` included: it is refused when read,
/// naming the column, as a key sent as `null` is elsewhere).
fn raw_column<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<Option<&'de RawValue>, D::Error> {
    <&RawValue>::deserialize(deserializer).map(Some)
}

/// A column of numbers or `null`s, `null` as NaN, read from its JSON text
/// into a vector allocated once.
///
/// Memory bound: a valid array of `n` numbers is at least `2n + 1` bytes
/// (`[`, a digit and a comma each, `]`), so the vector is sized from the
/// text's length, never from anything the text declares, and holds at most
/// 4 bytes per byte of its text (8 bytes a number); the commas, counted
/// first, make it exact for longer numbers. A column that is not an array
/// of numbers or nulls is a 422 naming it.
fn json_column(name: &'static str, raw: &RawValue) -> Result<Vec<f64>, ApiError> {
    let text = raw.get();
    let commas = text.bytes().filter(|&b| b == b',').count();
    let capacity = (commas + 1).min(text.len().saturating_sub(1) / 2);
    let mut values = Vec::with_capacity(capacity);
    let mut de = serde_json::Deserializer::from_str(text);
    serde::de::DeserializeSeed::deserialize(NumbersOrNulls(&mut values), &mut de)
        .and_then(|()| de.end())
        .map_err(|e| {
            ApiError::new(
                ErrorCode::InvalidBody,
                format!("request body does not match the schema: {name}: {e}"),
            )
            .with_field(name)
        })?;
    Ok(values)
}

/// Appends the numbers of a JSON array (`null` as NaN) to a vector.
struct NumbersOrNulls<'v>(&'v mut Vec<f64>);

impl<'de> serde::de::DeserializeSeed<'de> for NumbersOrNulls<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_seq(self)
    }
}

impl<'de> serde::de::Visitor<'de> for NumbersOrNulls<'_> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an array of numbers (or null)")
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        while let Some(value) = seq.next_element::<Option<f64>>()? {
            self.0.push(value.unwrap_or(f64::NAN));
        }
        Ok(())
    }
}

/// Many states given by their invariants (columns of equal length).
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"n": [1.0, 1.0, 2.0], "j": [0.3, 0.5, -1.0], "h": [0.05, 0.2, 0.1], "fields": ["p", "period", "precession_rad", "regime"]}))]
pub struct EnvelopesFromInvariants {
    /// `N` of each state; `null` is refused for its row (`not_finite`).
    pub n: Vec<Option<f64>>,
    /// `J` of each state.
    pub j: Vec<Option<f64>>,
    /// `H` of each state.
    pub h: Vec<Option<f64>>,
    /// `α ∈ [0, 1]`; default 0.458.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
    /// The output columns; default `p, period, precession_rad, regime`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fields: Option<Vec<EnvelopeField>>,
}

/// Many states given by their complex amplitudes (columns of equal length).
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"a_re": [0.6], "a_im": [0.0], "b_re": [0.3], "b_im": [0.1], "c_re": [0.2], "c_im": [-0.1]}))]
pub struct EnvelopesFromAmplitudes {
    /// `Re A` of each state.
    pub a_re: Vec<Option<f64>>,
    /// `Im A`.
    pub a_im: Vec<Option<f64>>,
    /// `Re B`.
    pub b_re: Vec<Option<f64>>,
    /// `Im B`.
    pub b_im: Vec<Option<f64>>,
    /// `Re C`.
    pub c_re: Vec<Option<f64>>,
    /// `Im C`.
    pub c_im: Vec<Option<f64>>,
    /// `α ∈ [0, 1]`; default 0.458.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
    /// The output columns; default `p, period, precession_rad, regime`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fields: Option<Vec<EnvelopeField>>,
}

/// The JSON body of `POST /envelopes`: the states in exactly one form.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(untagged)]
#[schema(as = EnvelopesRequest)]
#[allow(
    dead_code,
    reason = "the document's twin of the body: utoipa reads its shape, the body is read by its own parser"
)]
pub enum EnvelopesBodySchema {
    /// Invariant columns.
    Invariants(EnvelopesFromInvariants),
    /// Amplitude columns.
    Amplitudes(EnvelopesFromAmplitudes),
}

/// The JSON answer of `POST /envelopes`.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct EnvelopesResponse {
    /// Rows, in the order of the request.
    pub rows: u64,
    /// The output columns, in order (`error` and `error_detail` follow them).
    pub fields: Vec<EnvelopeField>,
    /// One array per field, then `error` and `error_detail`.
    pub columns: EnvelopeColumns,
    /// Counts of the rows.
    pub summary: BatchSummary,
}

/// The columns of the answer: each requested field, then the errors. Numbers
/// are `null` in a failed row and where the quantity has no value (`period`,
/// `k_complete` at the homoclinic point, `elliptic_parabolic_rad` at `h = 0`).
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
#[allow(missing_docs)]
pub struct EnvelopeColumns {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub j: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h_max: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c1_sq: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c2_sq: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c3_sq: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_approx: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ep_frequency: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub precession_rad: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub precession_deg: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub precession_rate: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_complete: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regime: Option<Vec<Option<RegimeOut>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dgc_rad: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alternative_rad: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimal_rad: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elliptic_parabolic_rad: Option<Vec<Option<f64>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub appendix_c_rad: Option<Vec<Option<f64>>>,
    /// The error code of each row (`ErrorDetail.code`'s list), `null` where
    /// the row is fine.
    #[schema(value_type = Vec<Option<String>>)]
    pub error: Vec<Option<String>>,
    /// What is wrong with the row, for people; `null` where it is fine.
    pub error_detail: Vec<Option<String>>,
}

/// Counts of a batch's rows.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct BatchSummary {
    /// All rows.
    pub rows: u64,
    /// Rows with values.
    pub ok: u64,
    /// Rows with an error.
    pub failed: u64,
    /// Failed rows by error code, in the order of the codes' names.
    pub errors: Vec<ErrorCount>,
}

/// How many rows failed with one error code.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ErrorCount {
    /// The code (one of `ErrorDetail.code`'s list).
    pub code: String,
    /// Rows that failed with it.
    pub rows: u64,
}

/// A parsed request: the state columns, which form, the options.
struct Parsed {
    columns: Vec<Vec<f64>>,
    amplitudes: bool,
    alpha: Alpha,
    fields: Vec<EnvelopeField>,
}

impl Parsed {
    fn states(&self) -> StateColumns<'_> {
        let c = &self.columns;
        if self.amplitudes {
            StateColumns::Amplitudes([&c[0], &c[1], &c[2], &c[3], &c[4], &c[5]])
        } else {
            StateColumns::Invariants([&c[0], &c[1], &c[2]])
        }
    }
}

/// The options: from the query, or (JSON only) from the body, not both.
fn options(
    query: &EnvelopesQuery,
    body_alpha: Option<f64>,
    body_fields: Option<Vec<EnvelopeField>>,
) -> Result<(Alpha, Vec<EnvelopeField>), ApiError> {
    let twice = |name: &str| {
        ApiError::new(
            ErrorCode::InvalidBody,
            format!("{name} is given both in the query and in the body: give it once"),
        )
        .with_field(name)
    };
    if query.alpha.is_some() && body_alpha.is_some() {
        return Err(twice("alpha"));
    }
    if query.fields.is_some() && body_fields.is_some() {
        return Err(twice("fields"));
    }
    let alpha = parse_alpha(query.alpha.or(body_alpha))?;
    let fields = match (&query.fields, body_fields) {
        (Some(list), _) => list
            .split(',')
            .map(|name| {
                EnvelopeField::parse(name.trim()).ok_or_else(|| {
                    ApiError::new(
                        ErrorCode::InvalidQuery,
                        format!("fields: {:?} is not a field of the answer", name.trim()),
                    )
                    .with_field("fields")
                })
            })
            .collect::<Result<Vec<_>, _>>()?,
        (None, Some(fields)) => fields,
        (None, None) => EnvelopeField::CORE.to_vec(),
    };
    if fields.is_empty() {
        return Err(
            ApiError::new(ErrorCode::InvalidBody, "fields: name at least one column")
                .with_field("fields"),
        );
    }
    Ok((alpha, fields))
}

/// A state column of the JSON body, by name (absent: `None`).
type BodyColumn<'a> = (&'static str, Option<&'a RawValue>);

/// The columns of a JSON body: exactly one complete form, of equal lengths.
fn json_columns(request: EnvelopesRequest<'_>) -> Result<(bool, Vec<Vec<f64>>), ApiError> {
    let r = request;
    let invariants = [("n", r.n), ("j", r.j), ("h", r.h)];
    let amplitudes = [
        ("a_re", r.a_re),
        ("a_im", r.a_im),
        ("b_re", r.b_re),
        ("b_im", r.b_im),
        ("c_re", r.c_re),
        ("c_im", r.c_im),
    ];
    let given = |form: &[BodyColumn<'_>]| form.iter().filter(|(_, c)| c.is_some()).count();
    let (amplitude_form, form): (bool, Vec<BodyColumn>) =
        match (given(&invariants), given(&amplitudes)) {
            (3, 0) => (false, invariants.into()),
            (0, 6) => (true, amplitudes.into()),
            _ => {
                return Err(ApiError::new(
                    ErrorCode::InvalidState,
                    "give the states as exactly one set of columns: n, j, h; or a_re, a_im, b_re, b_im, c_re, c_im",
                ))
            }
        };
    // The columns are independent texts: read side by side (reading the
    // numbers is most of a large JSON batch's time).
    let columns = form
        .into_par_iter()
        .map(|(name, c)| c.map_or(Ok(Vec::new()), |raw| json_column(name, raw)))
        .collect::<Result<_, _>>()?;
    Ok((amplitude_form, columns))
}

/// Refuse ragged columns and batches over the limit.
fn check_shape(names: &[&str], columns: &[Vec<f64>], max_states: u64) -> Result<usize, ApiError> {
    let rows = columns.first().map_or(0, Vec::len);
    if let Some((name, column)) = names.iter().zip(columns).find(|(_, c)| c.len() != rows) {
        return Err(ApiError::new(
            ErrorCode::InvalidBody,
            format!(
                "the columns differ in length: {} has {rows} rows, {name} has {}",
                names[0],
                column.len()
            ),
        )
        .with_field(*name));
    }
    if rows as u64 > max_states {
        return Err(ApiError::new(
            ErrorCode::OutOfRange,
            format!("the batch has {rows} states, more than this server's limit of {max_states}: split it"),
        )
        .with_field(names[0]));
    }
    Ok(rows)
}

/// The state columns of a `POST /envelopes` body in `encoding`, as the
/// handler reads them: whether they are amplitudes, and the columns in their
/// form's order. These are the service's decoders of untrusted bytes
/// (SECURITY.md), public for the fuzz targets (`fuzz/`) and the mutation
/// harness (`tests/decoders/`).
pub fn decode_states(encoding: Encoding, body: &[u8]) -> Result<(bool, Vec<Vec<f64>>), ApiError> {
    let parsed = parse(encoding, body, &EnvelopesQuery::default(), u64::MAX)?;
    Ok((parsed.amplitudes, parsed.columns))
}

/// Bytes that decoding `body` in `encoding` may allocate at its peak, on top
/// of the body itself, known before a byte is decoded: JSON, the state
/// columns, one `f64` for each value the commas allow (a column's vector is
/// sized from its commas, [`json_column`]), and at most [`STATE_COLUMNS_MAX`]
/// columns; Arrow, the state columns (sized from the rows the framing guard
/// has counted in the bytes present) and the reader's copy of one message at
/// a time, each at most the body's length. Plus [`DECODING_FIXED_BYTES`] for
/// the schema, the options and an error's message. `tests/decoders/` checks
/// every decoded body's peak against it; the handler reserves it.
pub fn decoding_bytes(encoding: Encoding, body: &[u8]) -> u64 {
    let variable = match encoding {
        Encoding::Json => {
            let commas = body.iter().filter(|&&b| b == b',').count() as u64;
            (commas + STATE_COLUMNS_MAX) * size::F64 as u64
        }
        Encoding::Arrow => 2 * body.len() as u64,
    };
    variable + DECODING_FIXED_BYTES
}

/// Bytes a failed row of a batch holds until the answer is written, beyond
/// its share of the columns: its error and message as the solver gives them,
/// their copies in the table, and their text in the answer (measured,
/// `tests/memory/`: about 270 a row).
const FAILED_ROW_BYTES: u64 = 320;

/// The most state columns of a body (the amplitude form's six).
const STATE_COLUMNS_MAX: u64 = AMPLITUDE_COLUMNS.len() as u64;

/// What decoding allocates besides the columns ([`decoding_bytes`]).
const DECODING_FIXED_BYTES: u64 = 64 * 1024;

/// Read the body as JSON or Arrow into its state columns and options.
fn parse(
    encoding: Encoding,
    body: &[u8],
    query: &EnvelopesQuery,
    max_states: u64,
) -> Result<Parsed, ApiError> {
    let (amplitudes, columns, alpha, fields) = match encoding {
        Encoding::Json => {
            let request: EnvelopesRequest<'_> = crate::http::extract::from_json_slice(body)?;
            let (alpha, fields) = options(query, request.alpha, request.fields.clone())?;
            let (amplitudes, columns) = json_columns(request)?;
            (amplitudes, columns, alpha, fields)
        }
        Encoding::Arrow => {
            let (alpha, fields) = options(query, None, None)?;
            let (form, columns) =
                arrow::decode_columns(body, &[&INVARIANT_COLUMNS, &AMPLITUDE_COLUMNS])?;
            (form == 1, columns, alpha, fields)
        }
    };
    let names: &[&str] = if amplitudes {
        &AMPLITUDE_COLUMNS
    } else {
        &INVARIANT_COLUMNS
    };
    check_shape(names, &columns, max_states)?;
    Ok(Parsed {
        columns,
        amplitudes,
        alpha,
        fields,
    })
}

/// Bytes a batch of `rows` rows may take at its peak: while it is computed,
/// the state columns and the solver's columns; while it is encoded, the
/// solver's columns (numbers move into the table; regimes become labels of 16
/// bytes) and the encoded answer (JSON text at most 25 bytes a number and 28
/// a label, Arrow 8 and 24; `null` errors 12 and 9). The failed rows' messages
/// come on top (about 100 bytes each).
fn predicted_bytes(
    rows: usize,
    fields: &[EnvelopeField],
    state_columns: usize,
    encoding: Encoding,
) -> u64 {
    let labels = fields
        .iter()
        .filter(|f| **f == EnvelopeField::Regime)
        .count() as u64;
    let numbers = fields.len() as u64 - labels;
    let (per_number, per_label, per_errors) = match encoding {
        Encoding::Json => (
            size::JSON_NUMBER_MAX as u64,
            size::JSON_LABEL_MAX as u64,
            12,
        ),
        Encoding::Arrow => (size::F64 as u64, 24, 9),
    };
    const F64: u64 = size::F64 as u64;
    let computing = state_columns as u64 * F64 + numbers * F64 + labels;
    let encoding = numbers * (F64 + per_number) + labels * (16 + per_label) + per_errors;
    rows as u64 * computing.max(encoding)
}

/// The batch as a table: the fields, then `error` and `error_detail`.
fn table(batch: Batch, fields: &[EnvelopeField]) -> Table {
    let rows = batch.rows;
    let mut columns: Vec<Column> = Vec::with_capacity(fields.len() + 2);
    let mut codes: BTreeMap<&'static str, u64> = BTreeMap::new();
    let mut error = Vec::with_capacity(batch.failures.len());
    let mut detail = Vec::with_capacity(batch.failures.len());
    for (row, failure) in batch.failures {
        let api: ApiError = failure.into();
        *codes.entry(api.code.as_str()).or_default() += 1;
        error.push((row, api.code.as_str().to_string()));
        detail.push((row, api.message));
    }
    for (&field, column) in fields.iter().zip(batch.columns) {
        let values = match column {
            batch::Column::Numbers(mut v) => {
                if field == EnvelopeField::PrecessionDeg {
                    v.iter_mut().for_each(|x| *x = x.to_degrees());
                }
                Values::Numbers(v)
            }
            batch::Column::Regimes(v) => Values::Labels(
                v.into_iter()
                    .map(|r| r.map(|r| RegimeOut::from(r).as_str()))
                    .collect(),
            ),
        };
        columns.push(Column::new(field.name(), values));
    }
    let failed: u64 = codes.values().sum();
    columns.push(Column::new(
        "error",
        Values::Sparse {
            rows,
            entries: error,
        },
    ));
    columns.push(Column::new(
        "error_detail",
        Values::Sparse {
            rows,
            entries: detail,
        },
    ));
    let mut metadata = vec![
        ("rows".to_string(), rows.to_string()),
        ("ok".to_string(), (rows as u64 - failed).to_string()),
        ("failed".to_string(), failed.to_string()),
    ];
    metadata.extend(
        codes
            .into_iter()
            .map(|(code, n)| (format!("errors.{code}"), n.to_string())),
    );
    Table { columns, metadata }
}

/// The JSON answer: `rows`, `fields`, `columns`, `summary`.
fn json_answer(table: &Table, fields: &[EnvelopeField]) -> Vec<u8> {
    let mut out = Vec::with_capacity(table.json_bytes_bound() + 256);
    let meta = |key: &str| {
        table
            .metadata
            .iter()
            .find(|(k, _)| k == key)
            .map_or("0", |(_, v)| v.as_str())
            .to_string()
    };
    out.extend_from_slice(format!("{{\"rows\":{},\"fields\":", meta("rows")).as_bytes());
    let names: Vec<&str> = fields.iter().map(|f| f.name()).collect();
    let _ = serde_json::to_writer(&mut out, &names);
    out.extend_from_slice(b",\"columns\":");
    table.write_json_columns(&mut out);
    let errors: Vec<ErrorCount> = table
        .metadata
        .iter()
        .filter_map(|(k, v)| {
            Some(ErrorCount {
                code: k.strip_prefix("errors.")?.to_string(),
                rows: v.parse().ok()?,
            })
        })
        .collect();
    out.extend_from_slice(
        format!(
            ",\"summary\":{{\"rows\":{},\"ok\":{},\"failed\":{},\"errors\":",
            meta("rows"),
            meta("ok"),
            meta("failed")
        )
        .as_bytes(),
    );
    let _ = serde_json::to_writer(&mut out, &errors);
    out.extend_from_slice(b"}}");
    out
}

/// The envelopes of many states, as columns.
///
/// The states are columns of equal length: `n, j, h`, or the amplitudes
/// `a_re, a_im, b_re, b_im, c_re, c_im`, in a JSON body or as the float64
/// columns of an Arrow IPC stream (`Content-Type:
/// application/vnd.apache.arrow.stream`; one or more record batches). The
/// answer is JSON, or an Arrow IPC stream when `Accept` prefers it: one
/// column per field (`fields`; default `p, period, precession_rad, regime`),
/// then `error` (the row's error code, `null` where fine) and
/// `error_detail`, in the order of the rows. A bad row (not finite, outside
/// the domain) fails alone: its code, and `null` in its other columns; the
/// summary counts the rows (JSON `summary`, Arrow schema metadata `rows`,
/// `ok`, `failed`, `errors.<code>`). Each value is the one `/envelope` gives
/// for the state, bit for bit.
///
/// Rules beyond the schema: at most `--max-batch-states` rows (default
/// 1 000 000; more: 422 `out_of_range`), a body of at most
/// `--batch-body-limit` bytes (default 48 MiB; more: 413); columns of unequal
/// length or both forms: 422; `alpha` and `fields` in the query or in the JSON
/// body, not both (an Arrow body takes them from the query).
#[utoipa::path(
    post,
    path = "/envelopes", operation_id = "post_envelopes",
    tag = "envelope",
    params(EnvelopesQuery),
    request_body(content(
        (EnvelopesBodySchema = "application/json"),
        (ArrowStream = "application/vnd.apache.arrow.stream"),
    )),
    responses(
        (status = 200, description = "One column per field and the rows' errors", content(
            (EnvelopesResponse = "application/json"),
            (ArrowStream = "application/vnd.apache.arrow.stream"),
        )),
        (status = 400, description = "Not JSON or not an Arrow IPC stream", body = ErrorBody),
        (status = 406, description = "Accept allows neither JSON nor Arrow", body = ErrorBody),
        (status = 408, description = "Body not received in full within the request time limit (`timeout`); the connection is closed", body = ErrorBody),
        (status = 413, description = "Body over the batch body limit", body = ErrorBody),
        (status = 415, description = "Body neither JSON nor Arrow", body = ErrorBody),
        (status = 422, description = "Ragged columns, no or both forms, over the state limit, bad options", body = ErrorBody),
        QueryRejections,
        Unavailable,
    )
)]
pub async fn envelopes_post(
    State(state): State<AppState>,
    ApiQuery(query): ApiQuery<EnvelopesQuery>,
    BodyEncoding(encoding): BodyEncoding,
    AnswerEncoding(answer_encoding): AnswerEncoding,
    body: BudgetedBody,
) -> Result<Response, ApiError> {
    let BudgetedBody {
        bytes,
        reservation: body_reservation,
    } = body;
    let max_states = state.settings.max_batch_states;
    let kernel = state.settings.kernel;
    let (answer, reservation) = state
        .solver
        .run(move || {
            // The body's reservation grows by what decoding it takes, then
            // becomes the answer's once the rows are known.
            let mut reservation: Reservation = body_reservation;
            let decoding = decoding_bytes(encoding, &bytes);
            reservation.resize_to(bytes.len() as u64 + decoding, "body")?;
            let parsed = parse(encoding, &bytes, &query, max_states)?;
            drop(bytes);
            let rows = parsed.columns.first().map_or(0, Vec::len);
            reservation.resize_to(
                predicted_bytes(rows, &parsed.fields, parsed.columns.len(), answer_encoding),
                "fields",
            )?;
            let quantities: Vec<Quantity> = parsed.fields.iter().map(|f| f.quantity()).collect();
            // Each failed row holds its message until the answer is
            // written: every row of a chunk is reserved as one that may fail
            // before the chunk is computed, and what did not fail given back.
            let growing = std::sync::Mutex::new((reservation, None));
            let lock = || {
                growing
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
            };
            let admit = |rows: usize| {
                let (reservation, refused) = &mut *lock();
                match reservation.grow_by(rows as u64 * FAILED_ROW_BYTES, "body") {
                    Ok(()) => true,
                    Err(e) => {
                        refused.get_or_insert(e);
                        false
                    }
                }
            };
            let settle = |rows: usize, failed: usize| {
                lock()
                    .0
                    .shrink_by(((rows - failed) as u64 * FAILED_ROW_BYTES) as usize);
            };
            let batch = batch::envelopes_admitting(
                kernel,
                parsed.states(),
                &quantities,
                parsed.alpha,
                &admit,
                &settle,
            );
            let (mut reservation, refused) = growing
                .into_inner()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            let Some(batch) = batch else {
                return Err(refused.unwrap_or_else(|| ApiError::internal("a chunk was refused")));
            };
            let fields = parsed.fields;
            drop(parsed.columns);
            let table = table(batch, &fields);
            let bytes = match answer_encoding {
                Encoding::Json => json_answer(&table, &fields),
                Encoding::Arrow => arrow::encode(table).map_err(ApiError::internal)?,
            };
            reservation.shrink_to(bytes.len());
            let rendered = Rendered {
                bytes,
                content_type: answer_encoding.content_type(),
            };
            Ok((rendered, reservation))
        })
        .await?;
    Ok(respond(answer, reservation, Caching::Untagged))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_name_is_its_serde_name() {
        for name in [
            "n",
            "j",
            "h",
            "h_max",
            "c1_sq",
            "c2_sq",
            "c3_sq",
            "p",
            "p_approx",
            "period",
            "frequency",
            "ep_frequency",
            "precession_rad",
            "precession_deg",
            "precession_rate",
            "m",
            "k_complete",
            "regime",
            "dgc_rad",
            "alternative_rad",
            "optimal_rad",
            "elliptic_parabolic_rad",
            "appendix_c_rad",
        ] {
            let field = EnvelopeField::parse(name).expect(name);
            assert_eq!(field.name(), name);
            assert_eq!(serde_json::to_value(field).expect("json"), name);
        }
        assert_eq!(EnvelopeField::parse("q"), None);
    }

    #[test]
    fn regime_labels_are_the_json_names() {
        use crate::solver::Regime;
        for regime in [
            Regime::Homoclinic,
            Regime::Conical,
            Regime::Cup,
            Regime::Cap,
            Regime::Planar,
            Regime::EllipticParabolic,
            Regime::Pulsating,
        ] {
            let dto = RegimeOut::from(regime);
            assert_eq!(serde_json::to_value(dto).expect("json"), dto.as_str());
        }
    }

    #[test]
    fn every_alternative_reads_as_the_request_the_service_parses() {
        let bodies = [
            serde_json::to_vec(&EnvelopesBodySchema::Invariants(EnvelopesFromInvariants {
                n: vec![Some(1.0), None],
                j: vec![Some(0.3), Some(0.1)],
                h: vec![Some(0.05), Some(0.0)],
                alpha: Some(0.5),
                fields: Some(vec![EnvelopeField::P]),
            })),
            serde_json::to_vec(&EnvelopesBodySchema::Amplitudes(EnvelopesFromAmplitudes {
                a_re: vec![Some(0.6)],
                a_im: vec![Some(0.0)],
                b_re: vec![Some(0.3)],
                b_im: vec![Some(0.1)],
                c_re: vec![Some(0.2)],
                c_im: vec![Some(-0.1)],
                alpha: None,
                fields: None,
            })),
        ];
        for body in bodies {
            let body = body.expect("serialise");
            let parsed =
                parse(Encoding::Json, &body, &EnvelopesQuery::default(), 10).expect("parses");
            assert_eq!(parsed.columns[0].len(), parsed.states().rows());
        }
    }
}
