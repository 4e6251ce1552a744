//! Side and top view of a throw: the planned ball path (flight model from
//! the nominal release) and the actual one (ground truth), with the cups.

use crate::error::{Error, Result};
use crate::harness::play::{PlayReport, TrajectoryRow};
use crate::plant::Scene;
use nalgebra::Vector3;
use plotters::prelude::*;
use std::path::Path;

/// Font for labels (Debian's fonts-dejavu-core); without it the plot has none.
const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Registers [`FONT`] as plotters' "sans-serif" (once); false if it is
/// missing (the plots and video captions then go without text).
pub(crate) fn register_font() -> bool {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *DONE.get_or_init(|| {
        let Ok(bytes) = std::fs::read(FONT) else {
            return false;
        };
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok()
    })
}

/// Plotters' errors carry no path: name the file being drawn.
pub(crate) fn output_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Output {
        path: path.to_path_buf(),
        reason: format!("plot: {e}"),
    }
}

/// [`throw_plot`] of an episode: its planned and actual ball paths, and the
/// scene's cups (rims, 40 mm radius).
pub fn episode_plot(path: &Path, scene: &Scene, report: &PlayReport) -> Result<()> {
    let cups: Vec<_> = scene
        .ids
        .cups
        .iter()
        .map(|c| (scene.sim.site_pose(c.rim).translation.vector, 0.04))
        .collect();
    throw_plot(
        path,
        &report.planned_path,
        &report.trajectory,
        &cups,
        report.target,
    )
}

/// Writes a PNG with the side view (x–z) above the top view (x–y).
pub fn throw_plot(
    path: &Path,
    planned: &[Vector3<f64>],
    actual: &[TrajectoryRow],
    cups: &[(Vector3<f64>, f64)],
    target: usize,
) -> Result<()> {
    let labels = register_font();
    let err = |e| output_error(path, e);
    let root = BitMapBackend::new(path, (1000, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (top, bottom) = root.split_vertically(450);
    let actual: Vec<Vector3<f64>> = actual.iter().map(|r| Vector3::from(r.pos)).collect();
    let x_range = -0.6..1.9;
    for (area, side) in [(top, true), (bottom, false)] {
        let (y_range, title) = if side {
            (-0.05..1.0, "side view (x, z)")
        } else {
            (-0.5..0.5, "top view (x, y)")
        };
        let mut b = ChartBuilder::on(&area);
        b.margin(12);
        if labels {
            b.caption(title, ("sans-serif", 18))
                .x_label_area_size(30)
                .y_label_area_size(40);
        }
        let mut chart = b.build_cartesian_2d(x_range.clone(), y_range).map_err(err)?;
        let mut mesh = chart.configure_mesh();
        if !labels {
            mesh.disable_x_mesh().disable_y_mesh().x_labels(0).y_labels(0);
        }
        mesh.draw().map_err(err)?;
        let coord = |p: &Vector3<f64>| (p.x, if side { p.z } else { p.y });
        for (k, (rim, radius)) in cups.iter().enumerate() {
            let colour = if k == target { RED } else { RGBColor(200, 120, 120) };
            if side {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(rim.x - radius, 0.0), (rim.x + radius, rim.z)],
                        colour.stroke_width(2),
                    )))
                    .map_err(err)?;
            } else {
                let pts: Vec<(f64, f64)> = (0..=40)
                    .map(|i| {
                        let a = i as f64 / 40.0 * std::f64::consts::TAU;
                        (rim.x + radius * a.cos(), rim.y + radius * a.sin())
                    })
                    .collect();
                chart
                    .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                    .map_err(err)?;
            }
        }
        let green = RGBColor(20, 150, 20);
        let planned_series = chart
            .draw_series(LineSeries::new(planned.iter().map(coord), BLUE.stroke_width(2)))
            .map_err(err)?;
        if labels {
            planned_series
                .label("planned")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE));
        }
        let actual_series = chart
            .draw_series(LineSeries::new(actual.iter().map(coord), green.stroke_width(2)))
            .map_err(err)?;
        if labels {
            actual_series
                .label("actual")
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], green));
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE)
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}
