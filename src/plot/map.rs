//! A heat map over the accessible `(J/N, H/N^{3/2})` domain with the `h_max`
//! curve and a colour bar (the paper's Figs. NumAna, DgcAna, Pamp).

use super::{err, PlotError, SIZE};
use plotters::prelude::*;

/// `values[i][k]` at `j[i]`, `h = u[k] h_max[i]` (normalised by `n`); `None` cells are left white.
pub fn map_svg(
    n: f64,
    j: &[f64],
    h_max: &[f64],
    u: &[f64],
    values: &[Vec<Option<f64>>],
    title: &str,
    unit: &str,
) -> Result<String, PlotError> {
    let scale_h = n * n.sqrt();
    let (lo, hi) = value_range(values);
    let h_top = h_max.iter().fold(0.0f64, |m, v| m.max(*v)) / scale_h * 1.05;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (plot, bar) = root.split_horizontally(SIZE.0 as i32 - 110);
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, 0.0..h_top.max(1e-300))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("J / N")
            .y_desc("H / N^(3/2)")
            .draw()
            .map_err(err)?;
        let colour = |v: f64| ViridisRGB::get_color_normalized(v, lo, hi);
        let dj = if j.len() > 1 { (j[1] - j[0]) / n } else { 1.0 };
        let mut cells = Vec::new();
        for (i, row) in values.iter().enumerate() {
            let (x0, x1) = (j[i] / n - 0.5 * dj, j[i] / n + 0.5 * dj);
            let hm = h_max[i] / scale_h;
            for (k, v) in row.iter().enumerate() {
                let Some(v) = v.filter(|v| v.is_finite()) else {
                    continue;
                };
                let du_lo = if k == 0 { 0.0 } else { 0.5 * (u[k] - u[k - 1]) };
                let du_hi = if k + 1 == u.len() {
                    0.0
                } else {
                    0.5 * (u[k + 1] - u[k])
                };
                let (y0, y1) = ((u[k] - du_lo) * hm, (u[k] + du_hi) * hm);
                cells.push(Rectangle::new([(x0, y0), (x1, y1)], colour(v).filled()));
            }
        }
        chart.draw_series(cells).map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                j.iter().zip(h_max).map(|(a, b)| (a / n, b / scale_h)),
                BLACK.stroke_width(3),
            ))
            .map_err(err)?
            .label("h_max(J)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(err)?;
        colour_bar(&bar, unit, (lo, hi))?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The range of the finite values (`[0, 1]` if there are none, or one value).
fn value_range(values: &[Vec<Option<f64>>]) -> (f64, f64) {
    let finite = values
        .iter()
        .flatten()
        .flatten()
        .copied()
        .filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

/// The colour bar of `[lo, hi]` in `unit`, in 64 steps of the viridis map.
fn colour_bar(
    bar: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    unit: &str,
    (lo, hi): (f64, f64),
) -> Result<(), PlotError> {
    let colour = |v: f64| ViridisRGB::get_color_normalized(v, lo, hi);
    let mut legend = ChartBuilder::on(bar)
        .margin_top(60)
        .margin_bottom(60)
        .margin_right(10)
        .y_label_area_size(60)
        .caption(unit, ("sans-serif", 16))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(err)?;
    legend
        .configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .disable_y_mesh()
        .y_label_style(("sans-serif", 14))
        .draw()
        .map_err(err)?;
    let steps = 64;
    legend
        .draw_series((0..steps).map(|s| {
            let a = lo + (hi - lo) * s as f64 / steps as f64;
            let b = lo + (hi - lo) * (s + 1) as f64 / steps as f64;
            Rectangle::new([(0.0, a), (1.0, b)], colour(0.5 * (a + b)).filled())
        }))
        .map_err(err)?;
    Ok(())
}
