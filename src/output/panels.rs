//! Several time histories stacked in one figure (SVG or PNG by the file extension): panels sharing the x axis,
//! each with its own y axis and legend, lines without markers (histories have hundreds of points). The shape of
//! the response figures of flight simulations: tip deflection, pitch, position, roll and yaw over time.

use super::plot::{Area, Drawn, Picture, PlotError, Series, register_font, render};
use plotters::prelude::*;
use std::path::Path;

/// One panel: its y-axis label and series.
pub struct Panel<'a> {
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
}

/// Axis range of the finite points of `series` along coordinate `k` (0 = x, 1 = y), widened when flat.
fn range(series: &[Series], k: usize) -> Option<(f64, f64)> {
    let (lo, hi) = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|p| if k == 0 { p.0 } else { p.1 })
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(v), a.1.max(v))
        });
    if lo > hi {
        return None;
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * (1.0 + hi.abs()) {
        0.05 * span
    } else {
        0.5 * (1e-3 + 1e-3 * hi.abs())
    };
    Some((lo - pad, hi + pad))
}

/// A tick label for `v` on an axis spanning `span`: as many decimals as the span needs for about ten ticks,
/// trailing zeros dropped.
fn tick(v: f64, span: f64) -> String {
    let decimals = if span > 0.0 {
        (1.0 - (span / 10.0).log10().floor()).clamp(0.0, 10.0) as usize
    } else {
        3
    };
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// Plot `panels` stacked vertically under `title`, sharing `x_label`. Written atomically.
pub fn plot_panels(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel],
) -> Result<(), PlotError> {
    register_font();
    let all: Vec<&Series> = panels.iter().flat_map(|p| p.series.iter()).collect();
    let x = all
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|p| p.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(v), a.1.max(v))
        });
    if x.0 > x.1 || panels.is_empty() {
        return Err(PlotError::Empty);
    }
    let x = if x.1 > x.0 { x } else { (x.0 - 0.5, x.1 + 0.5) };
    let size = (1000, 40 + 260 * panels.len() as u32);
    render(
        path,
        size,
        &PanelPlot {
            title,
            x_label,
            panels,
            x,
        },
    )
}

/// The arguments of [`draw`].
struct PanelPlot<'a> {
    title: &'a str,
    x_label: &'a str,
    panels: &'a [Panel<'a>],
    x: (f64, f64),
}

impl Picture for PanelPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: Area<DB>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        draw(root, self.title, self.x_label, self.panels, self.x)
    }
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    panels: &[Panel],
    (x0, x1): (f64, f64),
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 24))?;
    let colors = [BLUE, RED, GREEN, MAGENTA, BLACK, RGBColor(255, 140, 0)];
    for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let (y0, y1) = range(&panel.series, 1).unwrap_or((-1.0, 1.0));
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(panel.y_label)
            .x_label_formatter(&|v| tick(*v, x1 - x0))
            .y_label_formatter(&|v| tick(*v, y1 - y0))
            .draw()?;
        for (k, s) in panel.series.iter().enumerate() {
            let c = colors[k % colors.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))?
                .label(s.name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::tick;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick(0.15000000000000002, 0.5), "0.15");
        assert_eq!(tick(10.0, 10.0), "10");
        assert_eq!(tick(-0.0, 1.0), "0");
        assert_eq!(tick(0.1725, 0.07), "0.1725");
    }
}
