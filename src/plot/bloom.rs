//! The paper's Fig. Blooms: `A_maj = |A| + |B|` against `φ` in polar form (and
//! `−A_maj`), over a total precession of about 180°.

use super::{err, PlotError, SIZE};
use plotters::prelude::*;

/// Draw the bloom of a sampled series (`a_major[i]`, `phi[i]`).
pub fn bloom_svg(a_major: &[f64], phi: &[f64], title: &str) -> Result<String, PlotError> {
    let r = a_major
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-300)
        * 1.05;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(20)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(-r * 4.0 / 3.0..r * 4.0 / 3.0, -r..r)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("A_maj cos φ (amplitude units)")
            .y_desc("A_maj sin φ")
            .draw()
            .map_err(err)?;
        for (sign, color, label) in [(1.0, BLUE, "A_maj"), (-1.0, RED, "−A_maj")] {
            chart
                .draw_series(LineSeries::new(
                    a_major
                        .iter()
                        .zip(phi)
                        .map(|(a, p)| (sign * a * p.cos(), sign * a * p.sin())),
                    color.stroke_width(1),
                ))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}
