//! `report`: an HTML page of sweeps' results.

use super::args::JsonArg;
use crate::harness::report;
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// JSON lines of `sweep --games` and/or `sweep --episodes`.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Folder for index.html (created if missing).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    output: JsonArg,
}

pub fn report(a: ReportArgs) -> anyhow::Result<()> {
    let w = report::write(&a.files, &a.out)?;
    a.output.print(&w, || {
        format!(
            "wrote {} ({} kB): {} games, {} episodes, {} setups\n",
            w.index.display(),
            w.bytes / 1000,
            w.games,
            w.episodes,
            w.sections
        )
    })
}
