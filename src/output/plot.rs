//! Line and point plots (SVG or PNG by the file extension) with plotters; the DejaVu font is
//! embedded, so no system fonts are needed.

use plotters::prelude::*;
use std::path::Path;

/// Why a plot was not written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// No series has a point that can be drawn (finite, and positive on a logarithmic axis).
    #[error("nothing to plot")]
    Empty,
    /// The drawing backend failed.
    #[error("{0}")]
    Draw(String),
    /// The finished file could not be moved into place.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

/// One series: a name and (x, y) points.
pub struct Series<'a> {
    pub name: &'a str,
    pub points: &'a [(f64, f64)],
}

/// The whole drawing area of a plotters backend.
pub(crate) type Area<DB> = DrawingArea<DB, plotters::coord::Shift>;
/// What drawing on a backend returns.
pub(crate) type Drawn = Result<(), Box<dyn std::error::Error>>;

/// A picture that can be drawn on any plotters backend (PNG bitmap or SVG).
pub(crate) trait Picture {
    fn draw<DB: DrawingBackend>(&self, root: Area<DB>) -> Drawn
    where
        DB::ErrorType: 'static;
}

/// Draw `picture` on `size` pixels into `path`: PNG when the path ends in `.png`, else SVG; written whole or not
/// at all (a temporary sibling, removed when drawing fails, then renamed).
pub(crate) fn render(
    path: &Path,
    size: (u32, u32),
    picture: &impl Picture,
) -> Result<(), PlotError> {
    let extension = path.extension().and_then(|e| e.to_str());
    let tmp = path.with_extension(format!(
        "tmp{}.{}",
        std::process::id(),
        extension.unwrap_or("svg")
    ));
    let res = if extension == Some("png") {
        picture.draw(BitMapBackend::new(&tmp, size).into_drawing_area())
    } else {
        picture.draw(SVGBackend::new(&tmp, size).into_drawing_area())
    };
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(PlotError::Draw(e.to_string()));
    }
    Ok(std::fs::rename(&tmp, path)?)
}

pub(crate) fn register_font() {
    use std::sync::Once;
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// Series with more points than this are drawn as lines alone (markers would merge into a band).
const MARKERS_UP_TO: usize = 40;

/// Tick labels on a linear axis (about 10 ticks) and on a logarithmic one.
const TICKS: usize = 10;

/// The label of tick value `v` on an axis whose ticks are about `step` apart: the fewest decimals that
/// give back `v` to a millionth of the step, so `10`, not `10.000`, and `0.25` stays `0.25`; `0`, never
/// `-0`. On a logarithmic axis pass `step = v`.
pub fn tick_label(v: f64, step: f64) -> String {
    let tol = 1e-6 * step.abs();
    for d in 0..=12 {
        let s = format!("{v:.d$}");
        if s.parse::<f64>().is_ok_and(|p| (p - v).abs() <= tol) {
            return if s
                .trim_start_matches('-')
                .bytes()
                .all(|b| b == b'0' || b == b'.')
            {
                "0".into()
            } else {
                s
            };
        }
    }
    format!("{v:e}")
}

/// Plot series as lines, with markers when a series has few points (a single point is a marker
/// alone); `log_y` for a logarithmic y axis (non-positive values are left out). Tick labels by
/// [`tick_label`]. The file is written atomically.
pub fn plot_series(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> Result<(), PlotError> {
    register_font();
    let pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|(x, y)| x.is_finite() && y.is_finite() && (!log_y || *y > 0.0))
        .collect();
    if pts.is_empty() {
        return Err(PlotError::Empty);
    }
    let (mut x0, mut x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.0), a.1.max(p.0))
    });
    let (mut y0, mut y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.1), a.1.max(p.1))
    });
    if x1 <= x0 {
        x0 -= 0.5;
        x1 += 0.5;
    }
    if log_y {
        y0 /= 2.0;
        y1 *= 2.0;
    } else if y1 <= y0 {
        y0 -= 0.5;
        y1 += 0.5;
    } else {
        let ypad = 0.05 * (y1 - y0);
        y0 -= ypad;
        y1 += ypad;
    }
    let pad = 0.05 * (x1 - x0);
    let plot = SeriesPlot {
        title,
        x_label,
        y_label,
        series,
        log_y,
        ranges: (x0, x1, y0, y1, pad),
    };
    render(path, (900, 600), &plot)
}

/// The arguments of [`draw`].
struct SeriesPlot<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series<'a>],
    log_y: bool,
    ranges: (f64, f64, f64, f64, f64),
}

impl Picture for SeriesPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: Area<DB>) -> Drawn
    where
        DB::ErrorType: 'static,
    {
        draw(
            root,
            self.title,
            self.x_label,
            self.y_label,
            self.series,
            self.log_y,
            self.ranges,
        )
    }
}

#[allow(clippy::too_many_arguments)]
fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
    (x0, x1, y0, y1, pad): (f64, f64, f64, f64, f64),
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (x_step, y_step) = (
        (x1 - x0 + 2.0 * pad) / TICKS as f64,
        (y1 - y0) / TICKS as f64,
    );
    let colors = [
        BLUE,
        RED,
        GREEN,
        MAGENTA,
        CYAN,
        BLACK,
        RGBColor(255, 140, 0),
        RGBColor(128, 0, 128),
    ];
    let mut b = ChartBuilder::on(&root);
    b.caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(y_label)
                .x_labels(TICKS)
                .y_labels(TICKS)
                .x_label_formatter(&|v| tick_label(*v, x_step))
                .y_label_formatter(&|v| tick_label(*v, if log_y { *v } else { y_step }))
                .draw()?;
            for (k, s) in series.iter().enumerate() {
                let c = colors[k % colors.len()];
                let mut p: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite() && (!log_y || *y > 0.0))
                    .collect();
                p.sort_by(|a, b| a.0.total_cmp(&b.0));
                chart
                    .draw_series(LineSeries::new(p.clone(), c.stroke_width(2)))?
                    .label(s.name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                    });
                if p.len() <= MARKERS_UP_TO {
                    chart
                        .draw_series(p.iter().map(|&(x, y)| Circle::new((x, y), 3, c.filled())))?;
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }};
    }
    if log_y {
        body!(b.build_cartesian_2d((x0 - pad)..(x1 + pad), (y0..y1).log_scale())?);
    } else {
        body!(b.build_cartesian_2d((x0 - pad)..(x1 + pad), y0..y1)?);
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_the_decimals_the_step_needs() {
        assert_eq!(tick_label(10.0, 5.0), "10");
        assert_eq!(tick_label(0.25, 0.25), "0.25");
        assert_eq!(tick_label(0.30000000000000004, 0.1), "0.3");
        assert_eq!(tick_label(-1e-17, 0.1), "0");
        assert_eq!(tick_label(0.05, 0.05), "0.05");
        assert_eq!(tick_label(1.0, 1.0), "1");
        assert_eq!(tick_label(1.5, 1.5), "1.5");
    }

    #[test]
    fn a_plot_is_written_as_svg_and_png() {
        let dir = std::env::temp_dir().join(format!("flexrom-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let pts = [(0.0, 0.1), (10.0, 1.0), (30.0, 2.0)];
        let one = [(15.0, 0.5)];
        let series = [
            Series {
                name: "a",
                points: &pts,
            },
            Series {
                name: "b",
                points: &one,
            },
        ];
        for ext in ["svg", "png"] {
            let p = dir.join(format!("p.{ext}"));
            plot_series(&p, "t", "x", "y", &series, true).unwrap();
            assert!(std::fs::metadata(&p).unwrap().len() > 100);
        }
        let svg = std::fs::read_to_string(dir.join("p.svg")).unwrap();
        assert!(!svg.contains(".000<"), "no padded tick labels");
        std::fs::remove_dir_all(&dir).ok();
    }
}
