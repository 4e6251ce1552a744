//! `--target`, `--call` and `--voice` of `play` and `game`: the cup to
//! throw at, by number, by name, in a sentence or spoken in a WAV file,
//! read against the rack the robot is told (its names:
//! [`crate::brain::names`]); and `listen`.

use super::args::{JsonArg, LayoutArg, Usage, check_target};
use crate::brain::{call, names};
use crate::layout::Layout;
use crate::speech::{Heard, Listener};
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct CallArg {
    /// Target cup: a number (0 = the apex) or its name, the rack seen from
    /// the shooter's side ("front", "middle left", "back centre", ...: see
    /// the README). In a game, repeat it to call the first throws.
    #[arg(long, value_name = "CUP", conflicts_with = "call", allow_hyphen_values = true)]
    pub target: Vec<String>,
    /// The shot called in a sentence ("hit the back left cup", "go for the
    /// front one"). In a game, repeat it to call the first throws.
    #[arg(
        long,
        value_name = "TEXT",
        allow_hyphen_values = true,
        conflicts_with = "voice"
    )]
    pub call: Vec<String>,
    /// The shot called aloud, in a WAV file (any rate), recognised offline
    /// (PocketSphinx). Nothing heard, or no cup named: an error, no throw.
    #[arg(long, value_name = "FILE.wav", conflicts_with = "target")]
    pub voice: Vec<PathBuf>,
}

impl CallArg {
    /// The calls given (`--target`s or `--call`s), each checked against
    /// `layout`'s rack as told.
    pub fn calls(&self, layout: Layout) -> anyhow::Result<Vec<String>> {
        for t in &self.target {
            target(t, layout)?;
        }
        for c in &self.call {
            called(c, layout)?;
        }
        let mut calls: Vec<String> = self.target.iter().chain(&self.call).cloned().collect();
        if !self.voice.is_empty() {
            let mut listener = Listener::new(layout)?;
            for path in &self.voice {
                let heard = heard(&mut listener, path, layout)?;
                log::info!("heard \"{}\" in {}", heard.text, path.display());
                calls.push(heard.text);
            }
        }
        Ok(calls)
    }

    /// The one cup called for a single throw, if any.
    pub fn cup(&self, layout: Layout) -> anyhow::Result<Option<usize>> {
        let calls = self.calls(layout)?;
        if calls.len() > 1 {
            return Err(Usage(format!("one throw takes one call, got {}", calls.len())).into());
        }
        calls.first().map(|c| called(c, layout)).transpose()
    }
}

/// The names of `layout`'s rack as the robot is told it (none for a random
/// rack: numbers only).
pub fn rack_names(layout: Layout) -> Vec<String> {
    let rim = layout.table.cup().rim_radius;
    layout
        .told_rack()
        .and_then(|spots| names::cup_names(&spots, rim))
        .unwrap_or_default()
}

/// The cup `text` calls in `layout`'s rack.
pub fn called(text: &str, layout: Layout) -> anyhow::Result<usize> {
    let names = rack_names(layout);
    call::parse_call(text, &names, layout.cup_count()).map_err(|e| Usage(e.to_string()).into())
}

/// What `path` calls in `layout`'s rack: an error where nothing was heard
/// or what was heard names no cup.
fn heard(listener: &mut Listener, path: &Path, layout: Layout) -> anyhow::Result<Heard> {
    let heard = listener.listen(path, &rack_names(layout), layout.cup_count())?;
    if heard.cup.is_none() && heard.confidence < crate::speech::MIN_CONFIDENCE {
        return Err(crate::Error::HeardUnsure {
            path: path.to_owned(),
            text: heard.text,
            confidence: heard.confidence,
            least: crate::speech::MIN_CONFIDENCE,
        }
        .into());
    }
    if heard.cup.is_none() {
        let (path, text) = (path.to_owned(), heard.text);
        return Err(crate::Error::HeardNoCup { path, text }.into());
    }
    Ok(heard)
}

/// `listen`.
#[derive(Debug, Args)]
pub struct ListenArgs {
    /// The WAV file (any rate, mono or not).
    file: PathBuf,
    /// The rack whose names the call is read against.
    #[command(flatten)]
    layout: LayoutArg,
    #[command(flatten)]
    output: JsonArg,
}

/// Prints what was heard in a WAV file and the cup it names (null: none);
/// nothing heard at all is an error.
pub fn listen(a: ListenArgs) -> anyhow::Result<()> {
    let layout = a.layout.get();
    let heard = Listener::new(layout)?.listen(&a.file, &rack_names(layout), layout.cup_count())?;
    a.output.print(&heard, || {
        let cup = heard.cup.map_or("no cup".to_owned(), |k| format!("cup {k}"));
        format!(
            "heard \"{}\" ({cup}), confidence {:.2}\n",
            heard.text, heard.confidence
        )
    })
}

/// A `--target`: a whole number within the rack, or a cup's name.
fn target(text: &str, layout: Layout) -> anyhow::Result<usize> {
    match text.trim().parse::<i64>() {
        Ok(n) if n >= 0 => check_target(n as usize, layout),
        Ok(_) => Err(Usage(format!(
            "cup must be a whole number (0 = the apex) or a name, got {text}"
        ))
        .into()),
        Err(_) => called(text, layout),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::{Rack, Table};

    #[test]
    fn targets_are_numbers_or_names_and_bad_ones_are_usage_errors() {
        let six = Layout::default();
        assert_eq!(target("4", six).unwrap(), 4);
        assert_eq!(target("back left", six).unwrap(), 5);
        assert_eq!(target("Middle Right", six).unwrap(), 1);
        let ten = Layout::new(Table::Regulation, Rack::Ten);
        assert_eq!(target("back centre right", ten).unwrap(), 7);
        for bad in ["-1", "6", "banana", "back"] {
            let err = target(bad, six).unwrap_err();
            assert!(err.downcast_ref::<Usage>().is_some(), "{bad}: {err}");
        }
        let err = target("banana", six).unwrap_err().to_string();
        assert!(err.contains("banana") && err.contains("\"middle left\""), "{err}");
        // A random rack: numbers only.
        let random = Layout::new(Table::Seed, Rack::Random);
        assert_eq!(target("2", random).unwrap(), 2);
        assert!(target("front", random).is_err());
    }
}
