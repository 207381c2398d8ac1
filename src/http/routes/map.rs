//! `/map`: the grid of the paper's contour figures, as data.

use crate::http::encode::arrow;
use crate::http::encode::arrow::ArrowStream;
use crate::http::encode::media::{Encoding, Media};
use crate::http::encode::size;
use crate::http::encode::table::{number_text, write_json_number, Column, Table, Values};
use crate::http::error::code::ErrorCode;
use crate::http::error::{ApiError, ErrorBody};
use crate::http::extract::ApiQuery;
use crate::http::openapi::refusals::{QueryRejections, Unavailable};
use crate::http::runtime::large_response::{
    render, stream, Caching, ChunkSource, Rendered, CHUNK_BYTES,
};
use crate::http::state::AppState;
use crate::http::wire::{parse_alpha, parse_scale};
use crate::solver::map::{map_of, Map, MapPoint, Wanted, Worst};
use axum::extract::State;
use axum::http::{header, HeaderMap, HeaderValue};
use axum::response::Response;
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;
use std::sync::Arc;
use utoipa::{IntoParams, ToSchema};

/// Query of `GET /map`.
#[derive(Debug, Clone, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct MapQuery {
    /// `N`, in `[1e-100, 1e100]` (the map is scale invariant; default 1).
    #[param(example = 1.0)]
    #[param(minimum = 1e-100, maximum = 1e100)]
    pub n: Option<f64>,
    /// Points in `j` (interior of `(0, n)`), ≥ 2; `nj × nh ≤ 250 000`.
    #[param(example = 60)]
    #[param(minimum = 2, maximum = 125000)]
    pub nj: u64,
    /// Points in `h` for each `j`, from 0 to `h_max` (edge included), ≥ 2.
    #[param(example = 60)]
    #[param(minimum = 2, maximum = 125000)]
    pub nh: u64,
    /// `α ∈ [0, 1]` of (Optform) and (Papprox); default 0.458.
    #[param(example = 0.458)]
    #[param(minimum = 0.0, maximum = 1.0)]
    pub alpha: Option<f64>,
    /// The arrays to answer, comma-separated (default: all ten and the
    /// summary; the names of `MapResponse`'s arrays, e.g.
    /// `precession_rad,p`), and `summary` for the summary. Only what is named
    /// is computed: `precession_rad`, `p` and `period` come with the roots;
    /// `p_approx` and `error_p_approx` cost little more; each `error_deg_…`
    /// array needs the approximations (about as much again as the exact
    /// values); the summary needs all of them and a search for the best α
    /// (about three times the exact values alone). The summary comes when
    /// `fields` is absent, names `summary`, or names every array it is made
    /// from (the six error arrays). The axes (JSON) or the `j`, `u`, `h`
    /// columns (Arrow) always come.
    #[param(inline, value_type = Option<Vec<MapField>>, style = Form, explode = false)]
    #[param(example = json!(["precession_rad", "p", "error_deg_dgc"]))]
    pub fields: Option<String>,
}

/// One array of the map: a value per grid point, named as in the query's
/// `fields` and in both encodings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum MapField {
    /// Exact `Δφ`.
    PrecessionRad,
    /// Exact `P`.
    P,
    /// (Papprox).
    PApprox,
    /// The period.
    Period,
    /// (DulCush) − exact, degrees.
    ErrorDegDgc,
    /// (Altform) − exact.
    ErrorDegAlternative,
    /// (Optform) − exact.
    ErrorDegOptimal,
    /// (delphiEP) − exact.
    ErrorDegEllipticParabolic,
    /// Appendix C − exact.
    ErrorDegAppendixC,
    /// `p_approx − p`.
    ErrorPApprox,
    /// Not an array: the summary (worst errors, best α).
    Summary,
}

impl MapField {
    /// Every name `fields` takes: the arrays, then `summary`.
    pub const ALL: [MapField; 11] = [
        MapField::PrecessionRad,
        MapField::P,
        MapField::PApprox,
        MapField::Period,
        MapField::ErrorDegDgc,
        MapField::ErrorDegAlternative,
        MapField::ErrorDegOptimal,
        MapField::ErrorDegEllipticParabolic,
        MapField::ErrorDegAppendixC,
        MapField::ErrorPApprox,
        MapField::Summary,
    ];

    /// The arrays the summary is made from.
    const SUMMARY_INPUTS: [MapField; 6] = [
        MapField::ErrorDegDgc,
        MapField::ErrorDegAlternative,
        MapField::ErrorDegOptimal,
        MapField::ErrorDegEllipticParabolic,
        MapField::ErrorDegAppendixC,
        MapField::ErrorPApprox,
    ];

    /// The array's name in both encodings.
    pub fn name(self) -> &'static str {
        match self {
            MapField::PrecessionRad => "precession_rad",
            MapField::P => "p",
            MapField::PApprox => "p_approx",
            MapField::Period => "period",
            MapField::ErrorDegDgc => "error_deg_dgc",
            MapField::ErrorDegAlternative => "error_deg_alternative",
            MapField::ErrorDegOptimal => "error_deg_optimal",
            MapField::ErrorDegEllipticParabolic => "error_deg_elliptic_parabolic",
            MapField::ErrorDegAppendixC => "error_deg_appendix_c",
            MapField::ErrorPApprox => "error_p_approx",
            MapField::Summary => "summary",
        }
    }

    /// The value at a point (`None` where it is undefined).
    fn value(self, p: &MapPoint) -> Option<f64> {
        match self {
            MapField::PrecessionRad => Some(p.precession_rad),
            MapField::P => Some(p.p),
            MapField::PApprox => Some(p.p_approx),
            MapField::Period => p.period,
            MapField::ErrorDegDgc => Some(p.error_deg_dgc),
            MapField::ErrorDegAlternative => Some(p.error_deg_alternative),
            MapField::ErrorDegOptimal => Some(p.error_deg_optimal),
            MapField::ErrorDegEllipticParabolic => p.error_deg_elliptic_parabolic,
            MapField::ErrorDegAppendixC => Some(p.error_deg_appendix_c),
            MapField::ErrorPApprox => Some(p.error_p_approx),
            MapField::Summary => None,
        }
    }

    /// The arrays a query's `fields` names (all when absent), and whether
    /// the summary comes.
    fn parse_list(list: Option<&str>) -> Result<Selection, ApiError> {
        let Some(list) = list else {
            return Ok(Selection {
                arrays: MapField::ALL
                    .into_iter()
                    .filter(|&f| f != MapField::Summary)
                    .collect(),
                summary: true,
            });
        };
        let fields = list
            .split(',')
            .map(|name| {
                let name = name.trim();
                MapField::ALL
                    .into_iter()
                    .find(|f| f.name() == name)
                    .ok_or_else(|| {
                        ApiError::new(
                            ErrorCode::InvalidQuery,
                            format!("fields: {name:?} is not an array of the map"),
                        )
                        .with_field("fields")
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let summary = fields.contains(&MapField::Summary)
            || MapField::SUMMARY_INPUTS.iter().all(|f| fields.contains(f));
        Ok(Selection {
            arrays: fields
                .into_iter()
                .filter(|&f| f != MapField::Summary)
                .collect(),
            summary,
        })
    }
}

/// What a query asks of the map.
#[derive(Debug, Clone, PartialEq)]
struct Selection {
    /// The arrays, in the order named.
    arrays: Vec<MapField>,
    /// Whether the summary comes.
    summary: bool,
}

impl Selection {
    /// What the solver computes for it.
    fn wanted(&self) -> Wanted {
        let any = |fields: &[MapField]| self.arrays.iter().any(|f| fields.contains(f));
        Wanted {
            p_approx: any(&[MapField::PApprox, MapField::ErrorPApprox]),
            approximations: any(&MapField::SUMMARY_INPUTS[..5]),
            summary: self.summary,
        }
    }
}

/// Where an approximation is worst.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct WorstOut {
    /// Largest |error|, with its sign (degrees; for `p_approx`, in `P`).
    pub error: f64,
    /// `j` there.
    pub j: f64,
    /// `h` there.
    pub h: f64,
}

/// Largest errors of the approximations over the grid.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MaxErrors {
    /// (DulCush).
    pub dgc: WorstOut,
    /// (Altform).
    pub alternative: WorstOut,
    /// (Optform) with the request's α.
    pub optimal: WorstOut,
    /// (delphiEP), where defined (`h > 0`).
    pub elliptic_parabolic: WorstOut,
    /// Appendix C.
    pub appendix_c: WorstOut,
    /// (Papprox), in units of `P`.
    pub p_approx: WorstOut,
}

/// The α that minimises the largest error of (Optform) over the grid.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct BestAlpha {
    /// α (the paper found 0.458 by experiment).
    pub alpha: f64,
    /// The largest |error| of (Optform) at this α, degrees.
    pub max_abs_error_deg: f64,
}

/// Summary of the grid.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapSummary {
    /// Largest errors.
    pub max_abs_error_deg: MaxErrors,
    /// Best α.
    pub best_alpha: BestAlpha,
}

/// The grid: axes, `[nj][nh]` arrays, summary.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapResponse {
    /// `N`.
    pub n: f64,
    /// α used.
    pub alpha: f64,
    /// `j_i` (length nj).
    pub j: Vec<f64>,
    /// `h_max(n, j_i)` (length nj).
    pub h_max: Vec<f64>,
    /// `u_k = h/h_max` (length nh), from 0 to 1: `h_{ik} = u_k h_max_i`.
    pub u: Vec<f64>,
    /// Exact `Δφ`, eq. (dphi), radians.
    #[schema(value_type = Vec<Vec<f64>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub precession_rad: Option<Box<RawValue>>,
    /// Exact `P`, eq. (Pana).
    #[schema(value_type = Vec<Vec<f64>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p: Option<Box<RawValue>>,
    /// (Papprox).
    #[schema(value_type = Vec<Vec<f64>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p_approx: Option<Box<RawValue>>,
    /// Period, eq. (Period-T).
    #[schema(value_type = Vec<Vec<Option<f64>>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period: Option<Box<RawValue>>,
    /// Errors (approximation − exact) in degrees.
    #[schema(value_type = Vec<Vec<f64>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_deg_dgc: Option<Box<RawValue>>,
    /// See `error_deg_dgc`.
    #[schema(value_type = Vec<Vec<f64>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_deg_alternative: Option<Box<RawValue>>,
    /// See `error_deg_dgc`.
    #[schema(value_type = Vec<Vec<f64>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_deg_optimal: Option<Box<RawValue>>,
    /// See `error_deg_dgc`; `null` at `h = 0`, where (delphiEP) diverges.
    #[schema(value_type = Vec<Vec<Option<f64>>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_deg_elliptic_parabolic: Option<Box<RawValue>>,
    /// See `error_deg_dgc`.
    #[schema(value_type = Vec<Vec<f64>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_deg_appendix_c: Option<Box<RawValue>>,
    /// `p_approx − p`.
    #[schema(value_type = Vec<Vec<f64>>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_p_approx: Option<Box<RawValue>>,
    /// Summary: when `fields` is absent, names `summary`, or names the six
    /// error arrays.
    #[schema(value_type = MapSummary)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub summary: Option<MapSummary>,
}

fn worst(w: Worst) -> WorstOut {
    WorstOut {
        error: w.error,
        j: w.j,
        h: w.h,
    }
}

#[cfg(test)]
impl MapResponse {
    /// The answer with the arrays `fields`, as serde_json writes the
    /// documented type: what [`MapJson`] must write.
    fn new(m: &Map, fields: &[MapField]) -> MapResponse {
        let mut arrays: Vec<(MapField, Box<RawValue>)> = fields
            .iter()
            .map(|&f| {
                let rows: Vec<Vec<Option<f64>>> = m
                    .points
                    .iter()
                    .map(|row| row.iter().map(|p| f.value(p)).collect())
                    .collect();
                let text = serde_json::value::to_raw_value(&rows).expect("numbers and nulls");
                (f, text)
            })
            .collect();
        let mut take = |field: MapField| {
            arrays
                .iter()
                .position(|(f, _)| *f == field)
                .map(|i| arrays.swap_remove(i).1)
        };
        MapResponse {
            n: m.n,
            alpha: m.alpha,
            j: m.j.clone(),
            h_max: m.h_max.clone(),
            u: m.u.clone(),
            precession_rad: take(MapField::PrecessionRad),
            p: take(MapField::P),
            p_approx: take(MapField::PApprox),
            period: take(MapField::Period),
            error_deg_dgc: take(MapField::ErrorDegDgc),
            error_deg_alternative: take(MapField::ErrorDegAlternative),
            error_deg_optimal: take(MapField::ErrorDegOptimal),
            error_deg_elliptic_parabolic: take(MapField::ErrorDegEllipticParabolic),
            error_deg_appendix_c: take(MapField::ErrorDegAppendixC),
            error_p_approx: take(MapField::ErrorPApprox),
            summary: summary(m),
        }
    }
}

/// The map's summary in the answer, if it was computed.
fn summary(m: &Map) -> Option<MapSummary> {
    m.summary.map(|s| MapSummary {
        max_abs_error_deg: MaxErrors {
            dgc: worst(s.worst.dgc),
            alternative: worst(s.worst.alternative),
            optimal: worst(s.worst.optimal),
            elliptic_parabolic: worst(s.worst.elliptic_parabolic),
            appendix_c: worst(s.worst.appendix_c),
            p_approx: worst(s.worst.p_approx),
        },
        best_alpha: BestAlpha {
            alpha: s.best_alpha.alpha,
            max_abs_error_deg: s.best_alpha.max_abs_error_deg,
        },
    })
}

/// The JSON answer of a map written from its grid, chunk by chunk
/// ([`ChunkSource`]): the bytes serde_json writes for the [`MapResponse`] of
/// the same grid and arrays (a test compares them), without their text ever
/// being held whole.
#[derive(Clone)]
struct MapJson {
    grid: Arc<Map>,
    /// The arrays asked for, in `MapResponse`'s order (each once).
    arrays: Arc<[MapField]>,
    /// `{"n":…,"alpha":…,"j":[…],"h_max":[…],"u":[…]` (the answer without
    /// its arrays and summary, and its closing brace).
    head: Arc<[u8]>,
    /// `,"summary":{…}}`, or `}`.
    tail: Arc<[u8]>,
    at: At,
}

/// Where a [`MapJson`] has got to.
#[derive(Debug, Clone, Copy)]
enum At {
    /// In the head, before byte `offset`.
    Head {
        offset: usize,
    },
    /// In array `index`: its name written if `begun`, then every point
    /// before (`row`, `col`).
    Array {
        index: usize,
        begun: bool,
        row: usize,
        col: usize,
    },
    Tail,
}

impl MapJson {
    fn new(grid: Map, fields: &[MapField]) -> Result<MapJson, ApiError> {
        let arrays: Arc<[MapField]> = MapField::ALL
            .into_iter()
            .filter(|f| *f != MapField::Summary && fields.contains(f))
            .collect();
        let bare = MapResponse {
            n: grid.n,
            alpha: grid.alpha,
            j: grid.j.clone(),
            h_max: grid.h_max.clone(),
            u: grid.u.clone(),
            precession_rad: None,
            p: None,
            p_approx: None,
            period: None,
            error_deg_dgc: None,
            error_deg_alternative: None,
            error_deg_optimal: None,
            error_deg_elliptic_parabolic: None,
            error_deg_appendix_c: None,
            error_p_approx: None,
            summary: None,
        };
        let mut head = serde_json::to_vec(&bare).map_err(ApiError::internal)?;
        head.pop(); // its closing brace, written by the tail
        let tail = match summary(&grid) {
            Some(summary) => {
                let mut tail = b",\"summary\":".to_vec();
                serde_json::to_writer(&mut tail, &summary).map_err(ApiError::internal)?;
                tail.push(b'}');
                tail
            }
            None => b"}".to_vec(),
        };
        Ok(MapJson {
            grid: Arc::new(grid),
            arrays,
            head: head.into(),
            tail: tail.into(),
            at: At::Head { offset: 0 },
        })
    }

    /// The place after array `index`: the next array, or the tail.
    fn after(&self, index: usize) -> At {
        if index + 1 < self.arrays.len() {
            At::Array {
                index: index + 1,
                begun: false,
                row: 0,
                col: 0,
            }
        } else {
            At::Tail
        }
    }
}

impl ChunkSource for MapJson {
    fn write_next(&mut self, out: &mut Vec<u8>) -> bool {
        loop {
            match self.at {
                At::Head { offset } => {
                    let end = self
                        .head
                        .len()
                        .min(offset + CHUNK_BYTES - out.len().min(CHUNK_BYTES));
                    out.extend_from_slice(&self.head[offset..end]);
                    self.at = if end < self.head.len() {
                        At::Head { offset: end }
                    } else if self.arrays.is_empty() {
                        At::Tail
                    } else {
                        At::Array {
                            index: 0,
                            begun: false,
                            row: 0,
                            col: 0,
                        }
                    };
                }
                At::Array {
                    index,
                    begun,
                    mut row,
                    mut col,
                } => {
                    let field = self.arrays[index];
                    if !begun {
                        out.extend_from_slice(b",\"");
                        out.extend_from_slice(field.name().as_bytes());
                        out.extend_from_slice(b"\":[");
                    }
                    let rows = &self.grid.points;
                    let mut number = ryu::Buffer::new();
                    while row < rows.len() {
                        let points = &rows[row];
                        if col == 0 {
                            if row > 0 {
                                out.push(b',');
                            }
                            out.push(b'[');
                        }
                        while col < points.len() {
                            if col > 0 {
                                out.push(b',');
                            }
                            write_json_number(out, &mut number, field.value(&points[col]));
                            col += 1;
                            if out.len() >= CHUNK_BYTES {
                                self.at = At::Array {
                                    index,
                                    begun: true,
                                    row,
                                    col,
                                };
                                return false;
                            }
                        }
                        out.push(b']');
                        row += 1;
                        col = 0;
                    }
                    out.push(b']');
                    self.at = self.after(index);
                }
                At::Tail => {
                    out.extend_from_slice(&self.tail);
                    return true;
                }
            }
            if out.len() >= CHUNK_BYTES {
                return false;
            }
        }
    }
}

/// The map as a table of one row per grid point (row-major: every `h` of the
/// first `j`, then the next): `j`, `u`, `h`, then the arrays `fields`; the
/// grid's shape, `n`, `alpha` and the summary (as JSON text) in the metadata.
pub fn map_table(m: &Map, fields: &[MapField], summary: Option<&MapSummary>) -> Table {
    let (nj, nh) = (m.j.len(), m.u.len());
    let points = nj * nh;
    let mut j = Vec::with_capacity(points);
    let mut u = Vec::with_capacity(points);
    let mut h = Vec::with_capacity(points);
    for (&ji, &edge) in m.j.iter().zip(&m.h_max) {
        for &uk in &m.u {
            j.push(ji);
            u.push(uk);
            h.push(uk * edge);
        }
    }
    let mut columns = vec![
        Column::new("j", Values::Numbers(j)),
        Column::new("u", Values::Numbers(u)),
        Column::new("h", Values::Numbers(h)),
    ];
    columns.extend(fields.iter().map(|&f| {
        // Sized first: collected from the flattened rows, the vector would
        // grow by doubling, with the grid still held.
        let mut values = Vec::with_capacity(points);
        values.extend(
            m.points
                .iter()
                .flatten()
                .map(|p| f.value(p).unwrap_or(f64::NAN)),
        );
        Column::new(f.name(), Values::Numbers(values))
    }));
    let mut metadata = vec![
        ("nj".to_string(), nj.to_string()),
        ("nh".to_string(), nh.to_string()),
        ("n".to_string(), number_text(m.n)),
        ("alpha".to_string(), number_text(m.alpha)),
    ];
    if let Some(summary) = summary {
        metadata.push((
            "summary".to_string(),
            serde_json::to_string(summary).unwrap_or_default(),
        ));
    }
    Table { columns, metadata }
}

/// The exact precession, pulsation and the approximations' errors on a grid.
///
/// The grid covers the accessible domain (Figs. NumAna, DgcAna, Pamp): `nj`
/// values of `j` in `[0, n)` and, for each, `nh` values of `h` from 0 to
/// `h_max(n, j)`. Rules beyond the schema: `nj × nh ≤ 250 000`, and a
/// response predicted larger than the response budget is a 422 naming `nj`.
#[utoipa::path(
    get,
    path = "/map", operation_id = "get_map",
    tag = "map",
    params(MapQuery),
    responses(
        (status = 200, description = "The grid: JSON arrays `[nj][nh]`, or (when `Accept` prefers it) an Arrow IPC stream of one row per point with columns `j`, `u`, `h` and the arrays, and schema metadata `nj`, `nh`, `n`, `alpha`, `summary` (the JSON summary as text)", content(
            (MapResponse = "application/json"),
            (ArrowStream = "application/vnd.apache.arrow.stream"),
        )),
        (status = 406, description = "Accept allows neither JSON nor Arrow", body = ErrorBody),
        (status = 422, description = "Grid too large or parameters out of range", body = ErrorBody),
        QueryRejections,
        Unavailable,
    )
)]
pub async fn map_get(
    State(state): State<AppState>,
    ApiQuery(query): ApiQuery<MapQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let encoding = Encoding::accepted(&headers)?;
    let alpha = parse_alpha(query.alpha)?;
    let n = parse_scale(query.n)?;
    let selection = MapField::parse_list(query.fields.as_deref())?;
    let wanted = selection.wanted();
    let fields = selection.arrays;
    let (nj, nh) = (query.nj, query.nh);
    crate::solver::map::check_grid(nj, nh).map_err(ApiError::from)?;
    let predicted = predicted_bytes(nj, nh, fields.len() as u64, wanted.summary, encoding);
    let kernel = state.settings.kernel;
    let mut response = match encoding {
        // Streamed from the grid: tens of MB of text for the largest grids.
        Encoding::Json => {
            stream(&state, predicted, "nj", Caching::Tagged, move || {
                let grid = map_of(kernel, n, nj, nh, alpha, wanted)?;
                Ok((MapJson::new(grid, &fields)?, encoding.content_type()))
            })
            .await?
        }
        Encoding::Arrow => {
            render(&state, predicted, "nj", Caching::Tagged, move || {
                let grid = map_of(kernel, n, nj, nh, alpha, wanted)?;
                // The summary (if any) is what the metadata carries.
                let table = map_table(&grid, &fields, summary(&grid).as_ref());
                drop(grid);
                let bytes = arrow::encode(table).map_err(ApiError::internal)?;
                Ok(Rendered {
                    bytes,
                    content_type: encoding.content_type(),
                })
            })
            .await?
        }
    };
    response
        .headers_mut()
        .insert(header::VARY, HeaderValue::from_static("accept"));
    Ok(response)
}

/// What an Arrow map's encoding takes besides its columns: the schema and
/// its metadata (the summary's text), the writer's buffers (measured: about
/// 150 KB at 500 × 500).
const ARROW_FIXED_BYTES: u64 = 256 * 1024;

/// Memory a map may take until its body is sent (measured, `tests/memory/`):
/// while it is computed, the solver's points, axes and (with the summary)
/// the best-α search's copies. JSON: then the points alone, which the text is
/// streamed from (its window comes on top, `large_response::stream`).
/// Arrow: then the points and the table's columns (the three coordinates and
/// the arrays: 8 bytes a value and a validity bit), then the columns and the
/// encoded stream (as much again); the points are dropped before it.
fn predicted_bytes(nj: u64, nh: u64, arrays: u64, summary: bool, encoding: Encoding) -> u64 {
    let points = nj * nh;
    let point = std::mem::size_of::<MapPoint>() as u64;
    let axes = (2 * nj + nh) * size::F64 as u64;
    let search = if summary {
        crate::solver::map::SUMMARY_BYTES_PER_POINT
    } else {
        0
    };
    let computed = points * (point + search) + axes;
    match encoding {
        Encoding::Json => computed,
        Encoding::Arrow => {
            let column = points * size::F64 as u64 + points.div_ceil(8) + 64;
            let columns = (3 + arrays) * column;
            computed.max(points * point + columns).max(2 * columns) + axes + ARROW_FIXED_BYTES
        }
    }
}

#[cfg(test)]
mod field_names {
    use super::MapField;

    /// The schema's names of the arrays (serde's) are the names the query's
    /// `fields` is read with and the answers use.
    #[test]
    fn each_array_has_one_name() {
        for field in MapField::ALL {
            assert_eq!(
                serde_json::to_value(field).expect("name"),
                serde_json::json!(field.name())
            );
        }
    }
}

#[cfg(test)]
mod streamed_json {
    use super::*;
    use crate::solver::lanes::KernelPath;
    use crate::solver::state::Scale;

    /// The whole text a source writes, and its longest chunk.
    fn written(source: &MapJson) -> (Vec<u8>, usize) {
        let mut source = source.clone();
        let (mut text, mut longest) = (Vec::new(), 0);
        loop {
            let mut chunk = Vec::new();
            let done = source.write_next(&mut chunk);
            longest = longest.max(chunk.len());
            text.extend_from_slice(&chunk);
            assert!(text.len() < 100 << 20, "a source that never ends");
            if done {
                return (text, longest);
            }
        }
    }

    /// The streamed text is, byte for byte, serde_json's of the documented
    /// `MapResponse`, in chunks of at most `CHUNK_BYTES` and one value; its
    /// tag is the hash of those bytes.
    #[test]
    fn the_streamed_text_is_the_documented_answer_s() {
        let all: Vec<MapField> = MapField::ALL.to_vec();
        let cases: [(u64, u64, Vec<MapField>); 5] = [
            (3, 2, all.clone()),
            (2, 3, vec![MapField::Summary]),
            (7, 5, vec![MapField::Period, MapField::P, MapField::P]),
            (
                120,
                90,
                vec![MapField::ErrorDegEllipticParabolic, MapField::PrecessionRad],
            ),
            (2, 20_000, vec![MapField::P]),
        ];
        for (nj, nh, fields) in cases {
            let selection = MapField::parse_list(Some(
                &fields
                    .iter()
                    .map(|f| f.name())
                    .collect::<Vec<_>>()
                    .join(","),
            ))
            .expect("names");
            let scale = Scale::new(2.0).expect("n");
            let alpha = crate::solver::Alpha::new(0.3).expect("alpha");
            let grid = map_of(
                KernelPath::fastest(),
                scale,
                nj,
                nh,
                alpha,
                selection.wanted(),
            )
            .expect("grid");
            let expected = serde_json::to_vec(&MapResponse::new(&grid, &selection.arrays))
                .expect("serialises");
            let source = MapJson::new(grid, &selection.arrays).expect("source");
            let (text, longest) = written(&source);
            assert!(
                text == expected,
                "{nj} × {nh} {fields:?}: the streamed text differs"
            );
            assert!(
                longest <= CHUNK_BYTES + size::JSON_NUMBER_MAX + 1,
                "{longest}"
            );
            assert_eq!(
                crate::http::runtime::large_response::tag_of(&source),
                crate::http::middleware::caching::etag_of(&text)
            );
        }
    }
}
