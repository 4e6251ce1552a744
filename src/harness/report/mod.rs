//! `beerpong report`: one self-contained HTML page of sweep results, for a
//! person to open (no network, nothing beside it): per setup, the planners'
//! numbers and figures side by side.

pub mod data;
pub mod html;
pub mod plots;

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// What `write` wrote.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Written {
    pub index: PathBuf,
    pub games: usize,
    pub episodes: usize,
    /// Setups (ball, table, rack), each a section of the page.
    pub sections: usize,
    pub bytes: usize,
}

/// Reads the sweep files and writes `out/index.html` (creating `out`). The
/// input is read first: bad input leaves nothing behind.
pub fn write(files: &[PathBuf], out: &Path) -> Result<Written> {
    let input = data::read(files)?;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    std::fs::create_dir_all(out).map_err(io(out))?;
    let index = out.join("index.html");
    let page = html::page(&input, &index)?;
    std::fs::write(&index, &page).map_err(io(&index))?;
    Ok(Written {
        games: input.groups.iter().map(|g| g.games.len()).sum(),
        episodes: input.groups.iter().map(|g| g.episodes.len()).sum(),
        sections: input.sections().len(),
        bytes: page.len(),
        index,
    })
}
