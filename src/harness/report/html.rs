//! The page: one section per setup (ball, table, rack) with a summary
//! table and rows of figures, one column per planner, the figures inline
//! as `data:` URIs so the file needs nothing beside it and no network.

use super::data::{self, Group, Input, Rate, Setup, Stats, planner_name};
use super::plots::{self, Figure};
use crate::error::Result;
use base64::Engine;
use std::fmt::Write;
use std::path::Path;

const STYLE: &str = "body{font-family:'DejaVu Sans',sans-serif;margin:20px auto;max-width:1160px;color:#222}\
h1{font-size:26px;margin:0 0 6px}h2{font-size:20px;margin:28px 0 8px;border-bottom:2px solid #ccc}\
h3{font-size:15px;margin:16px 0 4px}p{margin:4px 0}\
table{border-collapse:collapse;margin:8px 0;font-size:13px}th,td{border:1px solid #ccc;padding:3px 7px;text-align:right}\
th{background:#f0f0f0}td.planner{text-align:left;font-weight:bold}\
.row{display:grid;gap:16px;grid-template-columns:repeat(var(--cols),minmax(0,1fr))}\
figure{margin:0}img{max-width:100%;height:auto;border:1px solid #ddd}\
figcaption{font-size:12px;color:#555}.none{font-size:13px;color:#888;padding:20px 0}";

/// The whole page; errors (a figure that cannot be drawn) name `path`.
pub fn page(input: &Input, path: &Path) -> Result<String> {
    let mut s = String::from("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">");
    let _ = write!(
        s,
        "<title>beerpong report</title><style>{STYLE}</style></head><body>"
    );
    s.push_str("<h1>beerpong report</h1>");
    s.push_str(&intro(input));
    for (setup, groups) in input.sections() {
        s.push_str(&section(path, setup, &groups)?);
    }
    s.push_str("</body></html>\n");
    Ok(s)
}

fn intro(input: &Input) -> String {
    let names: Vec<String> = input
        .files
        .iter()
        .map(|f| escape(&f.display().to_string()))
        .collect();
    let games: usize = input.groups.iter().map(|g| g.games.len()).sum();
    let episodes: usize = input.groups.iter().map(|g| g.episodes.len()).sum();
    let mut s = format!(
        "<p>{games} games and {episodes} episodes from {}. Rates carry their 95&nbsp;% Wilson intervals. \
         A game's throw hits when it comes to rest in any cup (that cup is taken away); an episode's, in its target.</p>",
        names.join(", ")
    );
    if !input.unplaced_failures.is_empty() {
        let _ = write!(
            s,
            "<p>{} failed games in files without a finished game to tell their setup by.</p>",
            input.unplaced_failures.len()
        );
    }
    s
}

/// One setup: the table of numbers, then the figures, planners side by side.
fn section(path: &Path, setup: Setup, groups: &[&Group]) -> Result<String> {
    let stats: Vec<Stats> = groups.iter().map(|g| Stats::of(g)).collect();
    let mut s = format!("<section><h2>{}</h2>", escape(&setup.title()));
    s.push_str(&summary_table(groups, &stats));
    for row in figure_rows(path, setup, groups, &stats)? {
        s.push_str(&row);
    }
    s.push_str("</section>");
    Ok(s)
}

fn summary_table(groups: &[&Group], stats: &[Stats]) -> String {
    let mut s = String::from(
        "<table><tr><th>planner</th><th>games</th><th>failed</th><th>cleared</th>\
         <th>throws to clear<br>median, 90th pct</th><th>throws hit (game)</th>\
         <th>from the fourth throw (game)</th><th>episodes</th><th>first throws hit (episodes)</th></tr>",
    );
    for (g, st) in groups.iter().zip(stats) {
        let name = planner_name(g.planner);
        let (failed, cleared, q, later) =
            st.games
                .as_ref()
                .map_or(("—".into(), "—".into(), "—".into(), "—".into()), |gs| {
                    let f = |q: Option<f64>| q.map_or("—".to_owned(), |v| format!("{v}"));
                    let later = &gs.from_fourth;
                    (
                        gs.failed.to_string(),
                        gs.cleared.to_string(),
                        format!("{}, {}", f(gs.throws_to_clear_median), f(gs.throws_to_clear_p90)),
                        Rate::of(later.rate.hits, later.rate.throws).text(),
                    )
                });
        let _ = write!(
            s,
            "<tr id=\"{}-{name}\"><td class=\"planner\">{name} planner</td><td>{}</td><td>{failed}</td><td>{cleared}</td>\
             <td>{q}</td><td class=\"game-rate\">{}</td><td class=\"from-fourth\">{later}</td><td>{}</td><td class=\"episode-rate\">{}</td></tr>",
            anchor(g.setup),
            g.games.len(),
            st.game_rate.text(),
            g.episodes.len(),
            st.episode_rate.text()
        );
    }
    s.push_str("</table>");
    s
}

/// The section's id: "seed-seed-six" (ball, table, rack).
fn anchor(setup: Setup) -> String {
    let ball = match setup.ball {
        crate::plant::BallKind::Seed => "seed",
        crate::plant::BallKind::Pingpong => "pingpong",
    };
    let table = setup.table.map_or("any", |t| t.name());
    let rack = setup.rack.map_or("any", |r| r.name());
    format!("{ball}-{table}-{rack}")
}

/// One figure of a group, with its caption; `None`: no data for it.
type Cell = Option<(Figure, String)>;

/// The rows of figures that some planner of the section has data for.
fn figure_rows(path: &Path, setup: Setup, groups: &[&Group], stats: &[Stats]) -> Result<Vec<String>> {
    let scale = Scale::of(setup, groups, stats);
    let mut rows = Vec::new();
    let mut add = |title: &str, cells: Vec<Cell>| {
        if cells.iter().any(Option::is_some) {
            rows.push(row(title, groups, cells));
        }
    };
    let each = |f: &dyn Fn(&Group, &Stats) -> Result<Cell>| -> Result<Vec<Cell>> {
        groups.iter().zip(stats).map(|(g, st)| f(g, st)).collect()
    };
    add(
        "Where the balls came down around their target (top view, the rim to scale)",
        each(&|g, _| scatter_cell(path, setup, g))?,
    );
    add(
        "The same landings around each target of the rack (top view, the cups to scale)",
        each(&|g, _| rack_cell(path, setup, g))?,
    );
    add(
        "Game throws: hit rate per target cup",
        each(&|g, st| rate_cell(path, g, &st.game_per_cup, 0, scale.cups, "target cup"))?,
    );
    add(
        "Game throws: hit rate by throw index",
        each(&|g, st| rate_cell(path, g, &st.by_throw, 1, scale.throws, "throw of the game"))?,
    );
    add(
        "Throws to clear the rack",
        each(&|g, st| clear_cell(path, g, st, &scale))?,
    );
    add(
        "Episodes (first throws): hit rate per target cup",
        each(&|g, st| rate_cell(path, g, &st.episode_per_cup, 0, scale.episode_cups, "target cup"))?,
    );
    Ok(rows)
}

fn row(title: &str, groups: &[&Group], cells: Vec<Cell>) -> String {
    let mut s = format!(
        "<h3>{}</h3><div class=\"row\" style=\"--cols:{}\">",
        escape(title),
        groups.len()
    );
    for (g, cell) in groups.iter().zip(cells) {
        let name = planner_name(g.planner);
        match cell {
            Some((fig, caption)) => {
                let b64 = base64::engine::general_purpose::STANDARD.encode(&fig.png);
                let _ = write!(
                    s,
                    "<figure><img alt=\"{} ({name} planner)\" width=\"{}\" height=\"{}\" src=\"data:image/png;base64,{b64}\">\
                     <figcaption><b>{name} planner</b>: {}</figcaption></figure>",
                    escape(title),
                    fig.width,
                    fig.height,
                    escape(&caption)
                );
            }
            None => {
                let _ = write!(
                    s,
                    "<div class=\"none\"><b>{name} planner</b>: no data for this figure</div>"
                );
            }
        }
    }
    s.push_str("</div>");
    s
}

/// The axes planners side by side share.
struct Scale {
    cups: usize,
    episode_cups: usize,
    throws: usize,
    /// Throws to clear: the x axis' range and the y axis' top.
    clear: (usize, usize),
    clear_top: usize,
}

impl Scale {
    fn of(setup: Setup, groups: &[&Group], stats: &[Stats]) -> Scale {
        let cleared: Vec<usize> = groups
            .iter()
            .flat_map(|g| g.reports().filter_map(|r| r.throws_to_clear))
            .collect();
        let cup_count = setup.layout().map_or(1, |l| l.cup_count());
        let lo = cleared.iter().copied().min().unwrap_or(cup_count).min(cup_count);
        let hi = cleared.iter().copied().max().unwrap_or(cup_count).max(lo);
        let clear_top = stats
            .iter()
            .filter_map(|s| s.games.as_ref())
            .flat_map(|g| {
                g.throws_to_clear_histogram
                    .iter()
                    .copied()
                    .chain([g.games - g.cleared])
            })
            .max()
            .unwrap_or(1);
        Scale {
            cups: stats.iter().map(|s| s.game_per_cup.len()).max().unwrap_or(0),
            episode_cups: stats.iter().map(|s| s.episode_per_cup.len()).max().unwrap_or(0),
            throws: stats.iter().map(|s| s.by_throw.len()).max().unwrap_or(0),
            clear: (lo, hi),
            clear_top,
        }
    }
}

/// The close view: the same scale for every report of a table (3.5 rim
/// radii each way), so that spreads compare at a glance.
fn scatter_cell(path: &Path, setup: Setup, g: &Group) -> Result<Cell> {
    let Some(table) = setup.table else {
        return Ok(None);
    };
    let offsets = data::offsets(g);
    if offsets.is_empty() {
        return Ok(None);
    }
    let cup = table.cup();
    let view = plots::TopView {
        centre: [0.0, 0.0],
        half: 3.5 * cup.rim_radius,
        circles: vec![
            ([0.0, 0.0], cup.rim_radius, RIM),
            ([0.0, 0.0], cup.inner_rim_radius(), INNER_RIM),
        ],
        table: None,
        mm: true,
        x_desc: "along the table from the target's rim centre (mm)",
        y_desc: "across (mm)",
    };
    let fig = plots::top_view(path, &view, &offsets)?;
    let throws: usize = g.reports().map(|r| r.throw_log.len()).sum();
    let caption = format!(
        "{} of {throws} throws' landings (where the ball came down through the rims' height) relative to the target's true rim centre; \
         red: the rim, {:.0} mm across, pink: its inner edge{}",
        offsets.len(),
        2e3 * cup.rim_radius,
        beyond(fig.outside)
    );
    Ok(Some((fig, caption)))
}

/// The caption's note of landings beyond a top view's frame.
fn beyond(outside: usize) -> String {
    match outside {
        0 => String::new(),
        n => format!("; {n} beyond the frame, drawn hollow at its edge"),
    }
}

const RIM: plotters::style::RGBColor = plotters::style::RGBColor(200, 40, 40);
const INNER_RIM: plotters::style::RGBColor = plotters::style::RGBColor(230, 150, 150);

/// Each landing drawn at its target's spot in the rack as the rules lay it
/// out (the world may have moved the cups a little; the offset is from
/// where the cup truly was). A random rack has no fixed spots: none.
fn rack_cell(path: &Path, setup: Setup, g: &Group) -> Result<Cell> {
    let Some((layout, spots)) = setup.layout().and_then(|l| Some((l, l.told_rack()?))) else {
        return Ok(None);
    };
    let points: Vec<_> = data::offsets(g)
        .into_iter()
        .filter_map(|o| {
            let spot = spots.get(o.target)?;
            Some(data::Offset {
                dx: spot[0] + o.dx,
                dy: spot[1] + o.dy,
                ..o
            })
        })
        .collect();
    if points.is_empty() {
        return Ok(None);
    }
    let (cup, t) = (layout.table.cup(), layout.table.spec());
    let (xs, ys) = (spots.iter().map(|s| s[0]), spots.iter().map(|s| s[1]));
    let (x0, x1) = (xs.clone().fold(f64::MAX, f64::min), xs.fold(f64::MIN, f64::max));
    let (y0, y1) = (ys.clone().fold(f64::MAX, f64::min), ys.fold(f64::MIN, f64::max));
    let view = plots::TopView {
        centre: [0.5 * (x0 + x1), 0.5 * (y0 + y1)],
        half: 0.5 * (x1 - x0).max(y1 - y0) + cup.rim_radius + 0.12,
        circles: spots.iter().map(|&s| (s, cup.rim_radius, RIM)).collect(),
        table: Some([t.near_end, t.far_end(), -0.5 * t.width, 0.5 * t.width]),
        mm: false,
        x_desc: "x, along the table from the robot (m)",
        y_desc: "y (m)",
    };
    let fig = plots::top_view(path, &view, &points)?;
    let caption = format!(
        "the {} rack's rims at their nominal spots, {:.0} mm across, and the table's edge (brown); \
         each landing at its target's spot plus its offset from that cup's true rim centre{}",
        layout.rack.name(),
        2e3 * cup.rim_radius,
        beyond(fig.outside)
    );
    Ok(Some((fig, caption)))
}

/// Hit rates as bars; none where no throw was made (no such lines).
fn rate_cell(
    path: &Path,
    g: &Group,
    rates: &[Rate],
    first: usize,
    slots: usize,
    x_desc: &str,
) -> Result<Cell> {
    if rates.iter().all(|r| r.n == 0) {
        return Ok(None);
    }
    let fig = plots::rates(path, rates, first, slots, x_desc, plots::colour(g.planner))?;
    let caption = "bars: hit rate; whiskers: 95 % Wilson interval; above: hits/throws".to_owned();
    Ok(Some((fig, caption)))
}

fn clear_cell(path: &Path, g: &Group, st: &Stats, scale: &Scale) -> Result<Cell> {
    let Some(gs) = &st.games else {
        return Ok(None);
    };
    let not_cleared = gs.games - gs.cleared;
    let hist = &gs.throws_to_clear_histogram;
    let fig = plots::throws_to_clear(
        path,
        hist,
        not_cleared,
        scale.clear,
        scale.clear_top,
        plots::colour(g.planner),
    )?;
    let caption = format!(
        "{} of {} games cleared; grey: not cleared (throws spent, no cup in reach, or failed)",
        gs.cleared, gs.games
    );
    Ok(Some((fig, caption)))
}

/// Text for HTML: `&`, `<`, `>` and `"` escaped.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
