//! The JSON-lines files of sweeps, safe against a task killed mid-way: each
//! line is written whole, in one append, so a killed task leaves at worst a
//! cut last line, which readers skip (with a warning) and `--resume` cuts
//! off before it appends. Also: which indices merged files hold.

use crate::error::{Error, Result};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::collections::{BTreeMap, HashSet};
use std::fs::{File, OpenOptions};
use std::hash::Hash;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A JSON-lines file that workers append to as their lines come.
pub struct LineWriter {
    path: PathBuf,
    /// The file, and the first error writing it.
    file: Mutex<(File, Option<std::io::Error>)>,
}

impl LineWriter {
    /// Creates (or truncates) the file.
    pub fn create(path: &Path) -> Result<LineWriter> {
        Self::open(
            path,
            OpenOptions::new().append(true).create(true).truncate(false),
            true,
        )
    }

    /// Opens the file to append to (creating it if missing); call
    /// [`read_to_resume`] first so that it ends with a whole line.
    pub fn append(path: &Path) -> Result<LineWriter> {
        Self::open(path, OpenOptions::new().append(true).create(true), false)
    }

    fn open(path: &Path, options: &OpenOptions, truncate: bool) -> Result<LineWriter> {
        let io = |source| Error::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = options.open(path).map_err(io)?;
        if truncate {
            file.set_len(0).map_err(io)?;
        }
        Ok(LineWriter {
            path: path.to_path_buf(),
            file: Mutex::new((file, None)),
        })
    }

    /// Appends `line` as one line of JSON; an error is kept for
    /// [`LineWriter::finish`].
    pub fn write_json(&self, line: &impl Serialize) {
        let mut guard = self.file.lock().unwrap_or_else(|p| p.into_inner());
        let (file, error) = &mut *guard;
        if error.is_none() {
            *error = append_line(file, line).err();
        }
    }

    /// The first error writing the file, if any.
    pub fn finish(self) -> Result<()> {
        let (_, error) = self.file.into_inner().unwrap_or_else(|p| p.into_inner());
        error.map_or(Ok(()), |source| {
            Err(Error::Io {
                path: self.path,
                source,
            })
        })
    }
}

/// The whole line with its newline in one `write_all` on a file opened for
/// appending (one write at the end of the file), then to the disk, so that
/// a task killed or a node lost later keeps it.
fn append_line(file: &mut File, line: &impl Serialize) -> std::io::Result<()> {
    let mut text = serde_json::to_vec(line).map_err(std::io::Error::from)?;
    text.push(b'\n');
    file.write_all(&text)?;
    file.sync_data()
}

/// Reads a file of JSON lines of `T`, skipping blank lines; a line that is
/// not one is an error naming the file, the line and `what` it should be,
/// except a last line without its newline (cut by a killed task), which is
/// skipped with a warning.
pub fn read_json_lines<T: DeserializeOwned>(path: &Path, what: &str) -> Result<Vec<T>> {
    Ok(read_numbered(path, what)?
        .lines
        .into_iter()
        .map(|(_, l)| l)
        .collect())
}

/// The lines of a file with their line numbers (1-based), and where a cut
/// last line starts (a byte offset), if there is one.
pub struct Numbered<T> {
    pub lines: Vec<(usize, T)>,
    pub cut_at: Option<u64>,
}

/// As [`read_json_lines`], with line numbers and the cut line's offset.
pub fn read_numbered<T: DeserializeOwned>(path: &Path, what: &str) -> Result<Numbered<T>> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut lines = Vec::new();
    let mut start = 0;
    for (n, raw) in bytes.split_inclusive(|b| *b == b'\n').enumerate() {
        let (offset, whole) = (start, raw.ends_with(b"\n"));
        start += raw.len();
        let text = String::from_utf8_lossy(raw);
        if text.trim().is_empty() {
            continue;
        }
        match serde_json::from_str(&text) {
            Ok(line) => lines.push((n + 1, line)),
            Err(_) if !whole => {
                log::warn!(
                    "{}:{}: a cut last line (a task killed while writing it?) is skipped",
                    path.display(),
                    n + 1
                );
                return Ok(Numbered {
                    lines,
                    cut_at: Some(offset as u64),
                });
            }
            Err(e) => {
                return Err(Error::Parse {
                    path: path.to_path_buf(),
                    line: n + 1,
                    message: format!("not {what} line: {e}"),
                });
            }
        }
    }
    Ok(Numbered { lines, cut_at: None })
}

/// The lines already in a file that a sweep resumes, after making it end
/// with a whole line: a cut last line is cut off, a whole last line without
/// its newline gets one. A missing file holds nothing yet.
pub fn read_to_resume<T: DeserializeOwned>(path: &Path, what: &str) -> Result<Vec<(usize, T)>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let read = read_numbered(path, what)?;
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = OpenOptions::new().append(true).open(path).map_err(io)?;
    if let Some(at) = read.cut_at {
        file.set_len(at).map_err(io)?;
    } else if !std::fs::read(path).map_err(io)?.ends_with(b"\n") && !read.lines.is_empty() {
        (&file).write_all(b"\n").map_err(io)?;
    }
    Ok(read.lines)
}

/// Which indices of a sweep (from `seed_base`) of `expected` merged lines
/// are missing, and which come more than once (the first
/// [`Coverage::LISTED`] of each).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Coverage {
    pub seed_base: u64,
    pub expected: usize,
    pub missing_count: usize,
    pub missing: Vec<usize>,
    pub duplicated_count: usize,
    pub duplicated: Vec<usize>,
}

impl Coverage {
    /// How many indices of each kind are listed (a bad index far out
    /// must not make a list of billions).
    pub const LISTED: usize = 1000;

    /// Of the lines' `indices`, a sweep of `size` (as its lines record), or
    /// else up to the highest index seen.
    pub fn of(seed_base: u64, indices: &[usize], size: Option<usize>) -> Coverage {
        let mut sorted = indices.to_vec();
        sorted.sort_unstable();
        let seen_to = sorted.last().map_or(0, |m| m + 1);
        let expected = size.unwrap_or(0).max(seen_to);
        let mut distinct = sorted.clone();
        distinct.dedup();
        let mut duplicated: Vec<usize> = sorted.windows(2).filter(|w| w[0] == w[1]).map(|w| w[0]).collect();
        duplicated.dedup();
        // The gaps between the distinct indices, and after the last.
        let bounds = distinct.iter().map(|&k| k as u128).chain([expected as u128]);
        let mut next = 0u128;
        let mut missing = Vec::new();
        let mut missing_count = 0u128;
        for k in bounds {
            missing_count += k.saturating_sub(next);
            missing.extend(
                (next..k)
                    .take(Self::LISTED - missing.len().min(Self::LISTED))
                    .map(|m| m as usize),
            );
            next = k + 1;
        }
        let duplicated_count = duplicated.len();
        duplicated.truncate(Self::LISTED);
        Coverage {
            seed_base,
            expected,
            missing_count: missing_count as usize,
            missing,
            duplicated_count,
            duplicated,
        }
    }

    /// An error naming the missing and duplicated indices, if any.
    pub fn check(&self) -> Result<()> {
        if self.missing_count == 0 && self.duplicated_count == 0 {
            return Ok(());
        }
        Err(Error::IncompleteSweep {
            seed_base: self.seed_base,
            expected: self.expected,
            missing_count: self.missing_count,
            missing: self.missing.clone(),
            duplicated_count: self.duplicated_count,
            duplicated: self.duplicated.clone(),
        })
    }
}

/// The coverage of each sweep among merged lines, given as (seed base,
/// index, the sweep's size if recorded), in order of seed base.
pub fn coverage_by_sweep(keys: impl IntoIterator<Item = (u64, usize, Option<usize>)>) -> Vec<Coverage> {
    let mut sweeps: BTreeMap<u64, (Vec<usize>, Option<usize>)> = BTreeMap::new();
    for (base, index, size) in keys {
        let sweep = sweeps.entry(base).or_default();
        sweep.0.push(index);
        sweep.1 = sweep.1.max(size);
    }
    sweeps
        .into_iter()
        .map(|(base, (indices, size))| Coverage::of(base, &indices, size))
        .collect()
}

/// `lines` with each `key` kept once (its first line), so that a summary
/// counts an episode once however often shards ran it.
pub fn first_of_each<L, K: Hash + Eq>(lines: Vec<L>, key: impl Fn(&L) -> K) -> Vec<L> {
    let mut seen = HashSet::new();
    lines.into_iter().filter(|l| seen.insert(key(l))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct L {
        index: usize,
    }

    fn write(path: &Path, n: usize) {
        let w = LineWriter::create(path).unwrap();
        (0..n).for_each(|index| w.write_json(&L { index }));
        w.finish().unwrap();
    }

    #[test]
    fn a_cut_last_line_is_skipped_and_cut_off_on_resume() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.jsonl");
        write(&path, 2);
        let whole = std::fs::read_to_string(&path).unwrap();
        assert_eq!(whole, "{\"index\":0}\n{\"index\":1}\n");
        // A task killed while writing its third line.
        std::fs::write(&path, format!("{whole}{{\"ind")).unwrap();
        assert_eq!(read_json_lines::<L>(&path, "an L").unwrap().len(), 2);
        let read = read_numbered::<L>(&path, "an L").unwrap();
        assert_eq!(read.cut_at, Some(whole.len() as u64));
        let done = read_to_resume::<L>(&path, "an L").unwrap();
        assert_eq!(done, vec![(1, L { index: 0 }), (2, L { index: 1 })]);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), whole);
        let w = LineWriter::append(&path).unwrap();
        w.write_json(&L { index: 2 });
        w.finish().unwrap();
        assert_eq!(read_json_lines::<L>(&path, "an L").unwrap().len(), 3);
        // A whole last line without its newline gets one before more come.
        std::fs::write(&path, "{\"index\":0}").unwrap();
        assert_eq!(read_to_resume::<L>(&path, "an L").unwrap().len(), 1);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "{\"index\":0}\n");
        // Nothing to resume from is nothing done.
        assert!(
            read_to_resume::<L>(&dir.path().join("new.jsonl"), "an L")
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn a_bad_whole_line_is_an_error_naming_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.jsonl");
        std::fs::write(&path, "{\"index\":0}\n\n{\"ind\n{\"index\":2}\n").unwrap();
        for err in [
            read_json_lines::<L>(&path, "an L").unwrap_err(),
            read_to_resume::<L>(&path, "an L").unwrap_err(),
        ] {
            match &err {
                Error::Parse { path: p, line: 3, .. } => assert_eq!(p, &path),
                other => panic!("{other:?}"),
            }
            assert!(err.to_string().contains("a.jsonl:3: not an L line"), "{err}");
        }
        assert!(LineWriter::create(&dir.path().join("no/such.jsonl")).is_err());
        // Creating truncates; appending keeps.
        write(&path, 3);
        write(&path, 1);
        assert_eq!(read_json_lines::<L>(&path, "an L").unwrap(), vec![L { index: 0 }]);
    }

    #[test]
    fn coverage_names_missing_and_duplicated_indices() {
        let c = Coverage::of(7, &[0, 2, 2, 3], Some(6));
        assert_eq!(
            (c.expected, &c.missing[..], &c.duplicated[..]),
            (6, &[1, 4, 5][..], &[2][..])
        );
        let err = c.check().unwrap_err();
        assert!(matches!(
            err,
            Error::IncompleteSweep {
                seed_base: 7,
                expected: 6,
                ..
            }
        ));
        let text = err.to_string();
        assert!(
            text.contains("3 of 6 missing (1, 4, 5)") && text.contains("1 given more than once (2)"),
            "{text}"
        );
        // Without the sweep's size, up to the highest index seen.
        assert_eq!(Coverage::of(0, &[1, 0, 3], None).missing, vec![2]);
        assert!(Coverage::of(0, &[1, 0, 2], Some(3)).check().is_ok());
        assert!(Coverage::of(0, &[], None).check().is_ok());
        // An index far out is counted, its gap listed only so far.
        let far = Coverage::of(0, &[0, usize::MAX - 1], None);
        assert_eq!((far.expected, far.missing_count), (usize::MAX, usize::MAX - 2));
        assert_eq!(far.missing.len(), Coverage::LISTED);
        assert_eq!(far.missing[0], 1);
        let kept = first_of_each(vec![(0, 'a'), (1, 'b'), (0, 'c')], |l| l.0);
        assert_eq!(kept, vec![(0, 'a'), (1, 'b')]);
        // Two sweeps of the same indices from two seed bases are not
        // duplicates of each other; each is checked on its own.
        let by_sweep = coverage_by_sweep([(1, 0, Some(2)), (3, 0, None), (1, 1, None), (3, 0, None)]);
        assert_eq!(by_sweep.len(), 2);
        assert!(by_sweep[0].check().is_ok());
        assert_eq!((by_sweep[1].seed_base, by_sweep[1].duplicated_count), (3, 1));
    }
}
