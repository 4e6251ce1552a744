//! `sweep --resume`: what a shard's file already holds, checked to be of
//! this sweep, so that a re-run task runs only the rest.

use crate::error::{Error, Result};
use crate::harness::jsonl;
use serde::de::DeserializeOwned;
use std::collections::HashSet;
use std::path::Path;

/// The lines of `path` (after cutting off a cut last line) that a sweep of
/// `indices` resumes from. Each must be one of `indices` and pass `check`
/// (which says how it differs from this sweep's line of that index, if it
/// does); a line of another sweep or shard is an error naming its line.
pub fn done<L: DeserializeOwned>(
    path: &Path,
    what: &str,
    indices: &[usize],
    index_of: impl Fn(&L) -> usize,
    check: impl Fn(&L) -> Option<String>,
) -> Result<Vec<L>> {
    let wanted: HashSet<usize> = indices.iter().copied().collect();
    let lines = jsonl::read_to_resume(path, what)?;
    let mut done = Vec::with_capacity(lines.len());
    for (line, l) in lines {
        let index = index_of(&l);
        let reason = if wanted.contains(&index) {
            check(&l)
        } else {
            Some("is not one of this shard's".to_owned())
        };
        if let Some(reason) = reason {
            return Err(Error::ResumeMismatch {
                path: path.to_path_buf(),
                line,
                index,
                reason,
            });
        }
        done.push(l);
    }
    Ok(done)
}

/// `indices` less those of `done`.
pub fn todo<L>(indices: &[usize], done: &[L], index_of: impl Fn(&L) -> usize) -> Vec<usize> {
    let done: HashSet<usize> = done.iter().map(index_of).collect();
    indices.iter().copied().filter(|k| !done.contains(k)).collect()
}

/// "has X where this sweep has Y" when they differ.
pub fn differs<T: PartialEq + std::fmt::Debug>(what: &str, found: T, expected: T) -> Option<String> {
    (found != expected).then(|| format!("has {what} {found:?} where this sweep has {expected:?}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_this_sweeps_lines_resume() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.jsonl");
        std::fs::write(&path, "[0, 10]\n[3, 13]\n[6, 1").unwrap();
        let index = |l: &(usize, u64)| l.0;
        let seed_ok = |l: &(usize, u64)| differs("seed", l.1, l.0 as u64 + 10);
        let shard = [0, 3, 6, 9];
        let done = done(&path, "a pair", &shard, index, seed_ok).unwrap();
        assert_eq!(done, vec![(0, 10), (3, 13)]);
        assert_eq!(todo(&shard, &done, index), vec![6, 9]);
        // Another seed base, another shard.
        std::fs::write(&path, "[0, 10]\n[3, 14]\n").unwrap();
        match super::done(&path, "a pair", &shard, index, seed_ok).unwrap_err() {
            Error::ResumeMismatch {
                line: 2,
                index: 3,
                reason,
                ..
            } => {
                assert_eq!(reason, "has seed 14 where this sweep has 13")
            }
            other => panic!("{other:?}"),
        }
        std::fs::write(&path, "[1, 11]\n").unwrap();
        let err = super::done(&path, "a pair", &shard, index, seed_ok).unwrap_err();
        assert!(
            err.to_string()
                .contains("line 1 (index 1) is not one of this shard's"),
            "{err}"
        );
    }
}
