//! The schematic of the paper's Fig. QED: the accessible domain in
//! `(J/N, H/H00)`, its edges and the special solutions at its corners.

use super::{err, PlotError, SIZE};
use crate::solver::h_max;
use plotters::prelude::*;

/// Draw the schematic.
pub fn regimes_svg() -> Result<String, PlotError> {
    let h00 = h_max(1.0, 0.0);
    let edge: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let j = i as f64 / 200.0;
            (j, h_max(1.0, j) / h00)
        })
        .collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("Regimes of the envelope (Fig. QED)", ("sans-serif", 22))
            .margin(20)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.05..1.1, -0.05..1.15)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("J / N")
            .y_desc("H / H00")
            .draw()
            .map_err(err)?;
        let mut area = edge.clone();
        area.push((1.0, 0.0));
        area.push((0.0, 0.0));
        chart
            .draw_series(std::iter::once(Polygon::new(
                area,
                RGBColor(200, 220, 240).filled(),
            )))
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(edge, BLACK.stroke_width(3)))
            .map_err(err)?
            .label("H = h_max(J): elliptic-parabolic modes, P = 0")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        let font = ("sans-serif", 15).into_font();
        let notes: [((f64, f64), &str); 7] = [
            ((0.02, 1.04), "cup / cap (Vitt & Gorelik): J = 0, H = ±H00"),
            ((0.78, 0.06), "conical: J = N"),
            ((0.03, 0.05), "homoclinic: J = H = 0 (vertical oscillation)"),
            ((0.4, 0.15), "H → 0: Δφ → 90°, P → 1 − J/N"),
            ((0.02, 0.55), "J = 0: planar, Δφ = 0"),
            ((0.1, 0.32), "strong pulsation, P → 1"),
            ((0.12, 0.75), "weak pulsation near the edge"),
        ];
        chart
            .draw_series(
                notes
                    .iter()
                    .map(|&(at, text)| Text::new(text, at, font.clone())),
            )
            .map_err(err)?;
        chart
            .draw_series(
                [(0.0, 1.0), (1.0, 0.0), (0.0, 0.0)]
                    .iter()
                    .map(|&p| Circle::new(p, 6, RED.filled())),
            )
            .map_err(err)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}
