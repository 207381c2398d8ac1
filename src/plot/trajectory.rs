//! `|A|, |B|, |C|` and the swing-plane azimuth `φ` against time.

use super::{err, PlotError, SIZE};
use plotters::prelude::*;

/// Two panels: the amplitudes above, `φ` below.
pub fn trajectory_svg(
    t: &[f64],
    abs: [&[f64]; 3],
    phi: &[f64],
    title: &str,
) -> Result<String, PlotError> {
    // The window sampled, which need not start at 0.
    let t_start = t.first().copied().unwrap_or(0.0);
    let t_end = t.last().copied().unwrap_or(1.0).max(t_start + 1e-300);
    let a_max = abs
        .iter()
        .flat_map(|c| c.iter())
        .fold(0.0f64, |m, v| m.max(*v))
        .max(1e-300)
        // Headroom above the curves for the legend in the upper right.
        * 1.45;
    let (p_lo, p_hi) = phi
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let pad = ((p_hi - p_lo) * 0.05).max(1e-3);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
        let (upper, lower) = root.split_vertically(SIZE.1 as i32 * 55 / 100);
        let mut top = ChartBuilder::on(&upper)
            .margin(12)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(t_start..t_end, 0.0..a_max)
            .map_err(err)?;
        top.configure_mesh()
            .y_desc("amplitude")
            .draw()
            .map_err(err)?;
        for (column, (color, label)) in
            abs.iter()
                .zip([(BLUE, "|A|"), (RED, "|B|"), (GREEN, "|C|")])
        {
            top.draw_series(LineSeries::new(
                t.iter().copied().zip(column.iter().copied()),
                color.stroke_width(2),
            ))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        top.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(err)?;
        let mut bottom = ChartBuilder::on(&lower)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(t_start..t_end, (p_lo - pad)..(p_hi + pad))
            .map_err(err)?;
        bottom
            .configure_mesh()
            .x_desc("t (time unit of the three-wave equations)")
            .y_desc("φ (rad)")
            .draw()
            .map_err(err)?;
        bottom
            .draw_series(LineSeries::new(
                t.iter().copied().zip(phi.iter().copied()),
                BLACK.stroke_width(2),
            ))
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}
