//! The report's figures, drawn with plotters into memory and encoded as
//! PNG, so that the page can carry them inline.

use super::data::{Landed, Offset, Rate};
use crate::brain::throw::Planner;
use crate::error::{Error, Result};
use crate::harness::plot::{output_error, register_font};
use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Pixel size of a bar chart.
pub const CHART: (u32, u32) = (560, 360);
/// Pixel size of a landing scatter (square: the rim is drawn to scale).
pub const SCATTER: (u32, u32) = (560, 560);

/// An encoded figure and its pixel size.
#[derive(Debug, Clone)]
pub struct Figure {
    pub png: Vec<u8>,
    pub width: u32,
    pub height: u32,
    /// A top view's landings beyond its frame (drawn hollow at the edge).
    pub outside: usize,
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Each planner keeps its colour in every figure.
pub fn colour(p: Planner) -> RGBColor {
    match p {
        Planner::Model => RGBColor(45, 105, 180),
        Planner::Seed => RGBColor(215, 120, 30),
    }
}

/// Draws into an RGB buffer of `size` with `draw` (told whether labels can
/// be written: without the font there are none) and encodes it as PNG;
/// errors name `path`, the page the figure is for.
fn render(path: &Path, size: (u32, u32), draw: impl FnOnce(&Area, bool) -> Result<()>) -> Result<Figure> {
    let labels = register_font();
    let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| output_error(path, e))?;
        draw(&root, labels)?;
        root.present().map_err(|e| output_error(path, e))?;
    }
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&buf, size.0, size.1, image::ExtendedColorType::Rgb8)
        .map_err(|e| Error::Output {
            path: path.to_path_buf(),
            reason: format!("PNG: {e}"),
        })?;
    Ok(Figure {
        png,
        width: size.0,
        height: size.1,
        outside: 0,
    })
}

/// A top view (x along the table, y across): circles (rims) drawn to
/// scale, a millimetre as tall as it is wide, and landings coloured by
/// what became of them.
#[derive(Debug, Clone)]
pub struct TopView {
    /// The middle of the view and its half width along the table (m).
    pub centre: [f64; 2],
    pub half: f64,
    /// Centre, radius (m) and colour of each circle.
    pub circles: Vec<([f64; 2], f64, RGBColor)>,
    /// The table's top (x from, to; y from, to; m), drawn as its edges.
    pub table: Option<[f64; 4]>,
    /// Axis labels in millimetres (a close view) or metres.
    pub mm: bool,
    pub x_desc: &'static str,
    pub y_desc: &'static str,
}

/// The landings (`dx`, `dy`: where they are in the view's frame, m) in
/// `view`; one beyond its frame is drawn hollow at the edge.
pub fn top_view(path: &Path, view: &TopView, points: &[Offset]) -> Result<Figure> {
    let mut outside = 0;
    let mut fig = render(path, SCATTER, |root, labels| {
        let err = |e| output_error(path, e);
        let u = if view.mm { 1e3 } else { 1.0 };
        let (cx, cy) = (u * view.centre[0], u * view.centre[1]);
        let (hx, hy) = (u * view.half, u * view.half * plot_aspect(path, root, labels)?);
        let mut chart = chart_builder(root, labels)
            .build_cartesian_2d(cx - hx..cx + hx, cy - hy..cy + hy)
            .map_err(err)?;
        mesh(&mut chart, path, labels, view)?;
        if let Some(table) = view.table {
            let brown = RGBColor(140, 90, 40).stroke_width(2);
            let edges = table_edges(table.map(|v| u * v), [cx - hx, cx + hx, cy - hy, cy + hy]);
            chart
                .draw_series(edges.into_iter().map(|e| PathElement::new(e, brown)))
                .map_err(err)?;
        }
        for &(c, r, colour) in &view.circles {
            let pts = circle(u * r)
                .into_iter()
                .map(|(x, y)| (u * c[0] + x, u * c[1] + y));
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(err)?;
        }
        for (landed, c, name) in [
            (Landed::Target, RGBColor(20, 150, 20), "in the target"),
            (Landed::OtherCup, RGBColor(230, 160, 0), "in another cup"),
            (Landed::Missed, RGBColor(120, 120, 120), "missed"),
        ] {
            let pts: Vec<_> = points.iter().filter(|o| o.landed == landed).collect();
            let series = chart
                .draw_series(pts.iter().map(|o| {
                    let (x, y) = (u * o.dx, u * o.dy);
                    let inside = (x - cx).abs() <= hx && (y - cy).abs() <= hy;
                    outside += usize::from(!inside);
                    let style = if inside { c.filled() } else { c.stroke_width(1) };
                    let at = (x.clamp(cx - hx, cx + hx), y.clamp(cy - hy, cy + hy));
                    Circle::new(at, 4, style)
                }))
                .map_err(err)?;
            if labels {
                series
                    .label(format!("{name} ({})", pts.len()))
                    .legend(move |(x, y)| Circle::new((x + 8, y), 4, c.filled()));
            }
        }
        if labels {
            legend(&mut chart, path)?;
        }
        Ok(())
    })?;
    fig.outside = outside;
    Ok(fig)
}

/// The edges of the table `[x0, x1, y0, y1]` that lie in the view (same
/// form), cut to it: plotters would pull the others onto the frame.
fn table_edges(t: [f64; 4], v: [f64; 4]) -> Vec<Vec<(f64, f64)>> {
    let within = |a: f64, lo: f64, hi: f64| (lo..=hi).contains(&a);
    let (ys, xs) = ((t[2].max(v[2]), t[3].min(v[3])), (t[0].max(v[0]), t[1].min(v[1])));
    let across = [t[0], t[1]]
        .into_iter()
        .filter(|&x| within(x, v[0], v[1]) && ys.0 < ys.1);
    let along = [t[2], t[3]]
        .into_iter()
        .filter(|&y| within(y, v[2], v[3]) && xs.0 < xs.1);
    across
        .map(|x| vec![(x, ys.0), (x, ys.1)])
        .chain(along.map(|y| vec![(xs.0, y), (xs.1, y)]))
        .collect()
}

/// The plotting area's height over its width in the top view's layout.
fn plot_aspect(path: &Path, root: &Area, labels: bool) -> Result<f64> {
    let chart = chart_builder(root, labels)
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)
        .map_err(|e| output_error(path, e))?;
    let (w, h) = chart.plotting_area().dim_in_pixel();
    Ok(h as f64 / w.max(1) as f64)
}

fn circle(r: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|i| {
            let a = i as f64 / 72.0 * std::f64::consts::TAU;
            (r * a.cos(), r * a.sin())
        })
        .collect()
}

fn chart_builder<'a, 'b>(root: &'a Area<'b>, labels: bool) -> ChartBuilder<'a, 'b, BitMapBackend<'b>> {
    let mut b = ChartBuilder::on(root);
    b.margin(12);
    if labels {
        b.x_label_area_size(42).y_label_area_size(56);
    }
    b
}

type Chart<'a> = ChartContext<
    'a,
    BitMapBackend<'a>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A top view's grid and axes.
fn mesh(chart: &mut Chart, path: &Path, labels: bool, view: &TopView) -> Result<()> {
    let metres = |v: &f64| format!("{:.2}", (v * 100.0).round() / 100.0 + 0.0);
    let format: &dyn Fn(&f64) -> String = if view.mm { &whole } else { &metres };
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(RGBColor(238, 238, 238)).max_light_lines(1);
    if labels {
        mesh.x_desc(view.x_desc)
            .y_desc(view.y_desc)
            .x_label_formatter(&format)
            .y_label_formatter(&format);
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(|e| output_error(path, e))
}

fn legend(chart: &mut Chart, path: &Path) -> Result<()> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()
        .map_err(|e| output_error(path, e))
}

/// Hit rates as bars with their 95 % Wilson intervals, slot `i` labelled
/// `first + i` (cups from 0, throws from 1); `slots` fixes the x axis so
/// that planners side by side share it. Slots without throws stay empty.
pub fn rates(
    path: &Path,
    rates: &[Rate],
    first: usize,
    slots: usize,
    x_desc: &str,
    c: RGBColor,
) -> Result<Figure> {
    render(path, CHART, |root, labels| {
        let err = |e| output_error(path, e);
        let slots = slots.max(rates.len()).max(1);
        let mut chart = chart_builder(root, labels)
            .build_cartesian_2d(-0.5..slots as f64 - 0.5, 0.0..1.12)
            .map_err(err)?;
        {
            let x_format = |v: &f64| format!("{}", v.round() as i64 + first as i64);
            let mut mesh = chart.configure_mesh();
            mesh.light_line_style(RGBColor(238, 238, 238)).max_light_lines(1);
            if labels {
                mesh.x_desc(x_desc)
                    .y_desc("hit rate")
                    .x_labels(slots.min(15))
                    .x_label_formatter(&x_format)
                    .y_label_formatter(&percent);
            } else {
                mesh.x_labels(0).y_labels(0);
            }
            mesh.draw().map_err(err)?;
        }
        for (i, r) in rates.iter().enumerate().filter(|(_, r)| r.n > 0) {
            let x = i as f64;
            let bar = Rectangle::new([(x - 0.35, 0.0), (x + 0.35, r.rate)], c.mix(0.75).filled());
            chart.draw_series(std::iter::once(bar)).map_err(err)?;
            chart.draw_series(error_bar(x, r.lo, r.hi)).map_err(err)?;
            if labels && slots <= 15 {
                let text = EmptyElement::at((x, r.hi))
                    + Text::new(format!("{}/{}", r.hits, r.n), (-12, -16), ("sans-serif", 13));
                chart.draw_series(std::iter::once(text)).map_err(err)?;
            }
        }
        Ok(())
    })
}

/// A vertical interval with caps.
fn error_bar(x: f64, lo: f64, hi: f64) -> Vec<PathElement<(f64, f64)>> {
    let s = BLACK.stroke_width(2);
    vec![
        PathElement::new(vec![(x, lo), (x, hi)], s),
        PathElement::new(vec![(x - 0.12, lo), (x + 0.12, lo)], s),
        PathElement::new(vec![(x - 0.12, hi), (x + 0.12, hi)], s),
    ]
}

/// How many games took each number of throws (`histogram[n]`) over
/// `lo..=hi`, and a grey last bar for the games not cleared; `top` is the
/// y axis' top, shared by planners side by side.
pub fn throws_to_clear(
    path: &Path,
    histogram: &[usize],
    not_cleared: usize,
    (lo, hi): (usize, usize),
    top: usize,
    c: RGBColor,
) -> Result<Figure> {
    render(path, CHART, |root, labels| {
        let err = |e| output_error(path, e);
        let last = hi + 1;
        let mut chart = chart_builder(root, labels)
            .build_cartesian_2d(lo as f64 - 0.5..last as f64 + 0.5, 0.0..top.max(1) as f64 * 1.1)
            .map_err(err)?;
        {
            let x_format = |v: &f64| {
                let n = v.round() as usize;
                if n == last {
                    "not".to_owned()
                } else {
                    n.to_string()
                }
            };
            let mut mesh = chart.configure_mesh();
            mesh.light_line_style(RGBColor(238, 238, 238)).max_light_lines(1);
            if labels {
                mesh.x_desc("throws to clear the rack (not: not cleared)")
                    .y_desc("games")
                    .x_labels((last - lo + 1).min(15))
                    .y_labels(top.clamp(1, 10) + 1)
                    .x_label_formatter(&x_format)
                    .y_label_formatter(&whole);
            } else {
                mesh.x_labels(0).y_labels(0);
            }
            mesh.draw().map_err(err)?;
        }
        let counts = (lo..=hi).map(|n| (n, histogram.get(n).copied().unwrap_or(0), c));
        let counts = counts.chain(std::iter::once((last, not_cleared, RGBColor(150, 150, 150))));
        let bars = counts.filter(|(_, k, _)| *k > 0).map(|(n, k, colour)| {
            let x = n as f64;
            Rectangle::new([(x - 0.4, 0.0), (x + 0.4, k as f64)], colour.mix(0.8).filled())
        });
        chart.draw_series(bars).map_err(err)?;
        Ok(())
    })
}

/// A whole number; never "-0".
fn whole(v: &f64) -> String {
    format!("{:.0}", v.round() + 0.0)
}

fn percent(v: &f64) -> String {
    format!("{:.0} %", 100.0 * v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_table_edges_in_view_are_drawn_cut_to_it() {
        // The seed table from a view of its far end: the far edge alone.
        let edges = table_edges([-0.1, 1.73, -0.445, 0.445], [1.3, 1.8, -0.25, 0.25]);
        assert_eq!(edges, vec![vec![(1.73, -0.25), (1.73, 0.25)]]);
        // A view of the whole table: all four, as they are.
        assert_eq!(
            table_edges([0.0, 1.0, -0.5, 0.5], [-1.0, 2.0, -1.0, 1.0]).len(),
            4
        );
        assert!(table_edges([0.0, 1.0, -0.5, 0.5], [2.0, 3.0, -1.0, 1.0]).is_empty());
    }

    #[test]
    fn axis_labels_never_read_minus_zero() {
        assert_eq!(whole(&-0.2), "0");
        assert_eq!(whole(&-50.0), "-50");
        assert_eq!(percent(&0.5), "50 %");
    }
}
