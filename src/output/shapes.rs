//! Mode shapes in 3-D (SVG or PNG by the file extension): one panel per mode, the structure's lines (beams and
//! rigid elements, [`structure_lines`]; beams thicker) undeformed in grey and displaced by the mode in colour, in an oblique
//! projection of the basic frame (span across, chord in depth, z up) with a small x-y-z triad. Both screen
//! directions have the same scale, so the shapes are not distorted; each mode is scaled so that its largest
//! translation is [`DISPLAY_FRACTION`] of the structure's largest extent.

use super::plot::{Area, Drawn, Picture, PlotError, register_font, render};
use super::vtk::structure_lines;
use crate::math::Vec3;
use crate::model::Model;
use plotters::prelude::*;
use std::path::Path;

/// The largest translation of a drawn mode, as a fraction of the structure's largest extent.
pub const DISPLAY_FRACTION: f64 = 0.15;

/// Panels per row.
const COLUMNS: usize = 3;

/// The view: azimuth about z from the -x axis and elevation above the x-y plane (degrees).
const AZIMUTH_DEG: f64 = 25.0;
const ELEVATION_DEG: f64 = 20.0;

/// A mode to draw: its panel title and the translation of every grid (basic frame, indexed like the model's
/// grids).
pub struct ModeShape<'a> {
    pub title: String,
    pub translations: &'a [Vec3],
}

/// The screen point of `x`: the oblique projection of the basic frame.
fn project(x: &Vec3) -> (f64, f64) {
    let (a, e) = (AZIMUTH_DEG.to_radians(), ELEVATION_DEG.to_radians());
    let across = a.cos() * x.y - a.sin() * x.x;
    let depth = a.cos() * x.x + a.sin() * x.y;
    (across, e.cos() * x.z - e.sin() * depth)
}

/// Draw `modes` of `model` under `title`, written atomically. An empty list or a model without grids is
/// [`PlotError::Empty`].
pub fn plot_mode_shapes(
    path: &Path,
    title: &str,
    model: &Model,
    modes: &[ModeShape],
) -> Result<(), PlotError> {
    if modes.is_empty() || model.grids.is_empty() {
        return Err(PlotError::Empty);
    }
    register_font();
    let rows = modes.len().div_ceil(COLUMNS);
    let cols = modes.len().min(COLUMNS);
    let size = (500 * cols as u32, 50 + 360 * rows as u32);
    render(
        path,
        size,
        &ShapesPlot {
            title,
            model,
            modes,
            grid: (rows, cols),
        },
    )
}

/// The arguments of [`draw`].
struct ShapesPlot<'a> {
    title: &'a str,
    model: &'a Model,
    modes: &'a [ModeShape<'a>],
    grid: (usize, usize),
}

impl Picture for ShapesPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: Area<DB>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        draw(root, self.title, self.model, self.modes, self.grid)
    }
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    model: &Model,
    modes: &[ModeShape],
    (rows, cols): (usize, usize),
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 24))?;
    let lines = structure_lines(model);
    let reference: Vec<Vec3> = model.grids.iter().map(|g| g.x).collect();
    let (lo, hi) = reference.iter().fold(
        (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), x| (lo.inf(x), hi.sup(x)),
    );
    let extent = (hi - lo).max().max(1e-9);
    let colors = [
        BLUE,
        RED,
        RGBColor(0, 140, 0),
        MAGENTA,
        RGBColor(255, 120, 0),
        CYAN,
    ];
    let grey = RGBColor(170, 170, 170);
    for (k, (area, mode)) in root
        .split_evenly((rows, cols))
        .iter()
        .zip(modes)
        .enumerate()
    {
        let umax = mode
            .translations
            .iter()
            .map(|u| u.norm())
            .fold(0.0, f64::max);
        let scale = if umax > 0.0 {
            DISPLAY_FRACTION * extent / umax
        } else {
            0.0
        };
        let undeformed: Vec<(f64, f64)> = reference.iter().map(project).collect();
        let deformed: Vec<(f64, f64)> = reference
            .iter()
            .zip(mode.translations)
            .map(|(x, u)| project(&(*x + *u * scale)))
            .collect();
        // Equal scales: widen the narrower range to the panel's aspect (caption and margins taken off).
        let (w, h) = area.dim_in_pixel();
        let (w, h) = ((w as f64 - 20.0).max(1.0), (h as f64 - 50.0).max(1.0));
        let (mut x0, mut x1, mut y0, mut y1) = undeformed.iter().chain(&deformed).fold(
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            |a, p| (a.0.min(p.0), a.1.max(p.0), a.2.min(p.1), a.3.max(p.1)),
        );
        let pad = 0.06 * extent;
        (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - 2.0 * pad, y1 + pad);
        let per_pixel = ((x1 - x0) / w).max((y1 - y0) / h);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let (hx, hy) = (0.5 * per_pixel * w, 0.5 * per_pixel * h);
        let mut chart = ChartBuilder::on(area)
            .caption(&mode.title, ("sans-serif", 18))
            .margin(10)
            .build_cartesian_2d((cx - hx)..(cx + hx), (cy - hy)..(cy + hy))?;
        let c = colors[k % colors.len()];
        // Beams (the first lines) drawn thicker than the rigid links.
        let beams = model.beams.len();
        for (points, color, beam_width) in [(&undeformed, grey, 1), (&deformed, c, 2)] {
            chart.draw_series(lines.iter().enumerate().map(|(l, &(a, b))| {
                let width = if l < beams { beam_width } else { 1 };
                PathElement::new(vec![points[a], points[b]], color.stroke_width(width))
            }))?;
        }
        // The triad of the basic axes at the lower left.
        let origin = (cx - hx + 0.04 * 2.0 * hx, cy - hy + 0.06 * 2.0 * hy);
        let length = 0.12 * extent;
        for (name, axis) in [("x", Vec3::x()), ("y", Vec3::y()), ("z", Vec3::z())] {
            let (px, py) = project(&(length * axis));
            let tip = (origin.0 + px, origin.1 + py);
            chart.draw_series(std::iter::once(PathElement::new(
                vec![origin, tip],
                BLACK.stroke_width(1),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                name.to_string(),
                tip,
                ("sans-serif", 13),
            )))?;
        }
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_projection_keeps_span_across_and_z_up() {
        let (a, _) = project(&Vec3::y());
        let (_, b) = project(&Vec3::z());
        let (c, d) = project(&Vec3::x());
        assert!(a > 0.8 && b > 0.8, "span across, z up");
        assert!(c.abs() < 0.5 && d.abs() < 0.5, "chord foreshortened");
    }
}
