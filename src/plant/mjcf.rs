//! Where the scene's files come from: the copy of `mjcf/` built into the
//! binary (the default, so that a copied or installed binary runs anywhere),
//! or a directory on disk (`--mjcf-dir`, `BEERPONG_MJCF_DIR`) for people
//! editing the model.

use crate::error::{Error, Result};
use crate::mujoco::{Model, Vfs};
use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The files of `mjcf/` at build time, by name (sorted), with their bytes.
static EMBEDDED: &[(&str, &[u8])] = include!(concat!(env!("OUT_DIR"), "/mjcf_files.rs"));

/// The environment variable naming a scene directory to load instead of
/// the built-in one.
pub const DIR_VAR: &str = "BEERPONG_MJCF_DIR";

/// The directory chosen on the command line (`--mjcf-dir`); it wins over
/// [`DIR_VAR`].
static CHOSEN_DIR: OnceLock<PathBuf> = OnceLock::new();

/// A tree of scene files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MjcfSource {
    /// The copy built into the binary.
    Embedded,
    /// The files of a directory.
    Dir(PathBuf),
}

/// Makes `dir` the scene directory for the rest of the process (the
/// command line's `--mjcf-dir`). The first choice stays: returns whether
/// this one was taken.
pub fn choose_dir(dir: PathBuf) -> bool {
    CHOSEN_DIR.set(dir).is_ok()
}

impl MjcfSource {
    /// The source in use: `--mjcf-dir`, else `BEERPONG_MJCF_DIR`, else the
    /// built-in tree.
    pub fn current() -> MjcfSource {
        if let Some(dir) = CHOSEN_DIR.get() {
            return MjcfSource::Dir(dir.clone());
        }
        match std::env::var_os(DIR_VAR) {
            Some(dir) if !dir.is_empty() => MjcfSource::Dir(dir.into()),
            _ => MjcfSource::Embedded,
        }
    }

    /// Where file `name` of this tree is, for messages: its path on disk, or
    /// `built-in mjcf/NAME`.
    pub fn label(&self, name: &str) -> PathBuf {
        match self {
            MjcfSource::Embedded => PathBuf::from(format!("built-in mjcf/{name}")),
            MjcfSource::Dir(dir) => dir.join(name),
        }
    }

    /// The bytes of file `name`.
    pub fn read(&self, name: &str) -> Result<Cow<'static, [u8]>> {
        match self {
            MjcfSource::Embedded => embedded(name).map(Cow::Borrowed).ok_or_else(|| Error::Io {
                path: self.label(name),
                source: std::io::ErrorKind::NotFound.into(),
            }),
            MjcfSource::Dir(dir) => {
                let path = dir.join(name);
                std::fs::read(&path)
                    .map(Cow::Owned)
                    .map_err(|source| Error::Io { path, source })
            }
        }
    }

    /// Every `.xml` file of the tree in a virtual file system, where
    /// MuJoCo resolves the includes.
    pub fn xml_tree(&self) -> Result<Vfs> {
        let mut vfs = Vfs::new()?;
        match self {
            MjcfSource::Embedded => {
                for (name, data) in EMBEDDED.iter().filter(|(n, _)| is_xml(n)) {
                    vfs.add(name, data)?;
                }
            }
            MjcfSource::Dir(dir) => {
                for path in xml_files(dir)? {
                    let data = std::fs::read(&path).map_err(|source| Error::Io {
                        path: path.clone(),
                        source,
                    })?;
                    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
                    vfs.add(name, &data)?;
                }
            }
        }
        Ok(vfs)
    }
}

impl MjcfSource {
    /// Loads file `root` of `vfs`, a tree of this source's files. An error
    /// names the root's path; when the root loads a file that MuJoCo cannot
    /// parse, it is `Error::BrokenInclude`, naming that file too (MuJoCo's
    /// message names only the root's include line, or none when nested).
    pub fn load(&self, vfs: &Vfs, root: &str) -> Result<Model> {
        Model::from_vfs(vfs, root).map_err(|err| match err {
            Error::Load { message, .. } => match self.unparsable(vfs, root) {
                Some(file) => Error::BrokenInclude {
                    root: self.label(root),
                    file: self.label(&file),
                    message,
                },
                None => Error::Load {
                    path: self.label(root),
                    message,
                },
            },
            other => other,
        })
    }

    /// The first file of `vfs` other than `root` that is not well-formed
    /// XML: each is included alone into an empty model, where a parse error
    /// can only be its own (its own includes are missing there: tinyxml's
    /// `XML_ERROR_FILE_*`, told apart).
    fn unparsable(&self, vfs: &Vfs, root: &str) -> Option<String> {
        const PROBE: &str = "beerpong_probe.xml";
        vfs.names()
            .iter()
            .filter(|n| *n != root && *n != PROBE)
            .find_map(|name| {
                let data = self.read(name).ok()?;
                let mut probe = Vfs::new().ok()?;
                probe.add(name, &data).ok()?;
                let wrapper = format!("<mujoco><include file=\"{name}\"/></mujoco>");
                probe.add(PROBE, wrapper.as_bytes()).ok()?;
                match Model::from_vfs(&probe, PROBE) {
                    // MuJoCo 2.2.2's text for tinyxml's errors: no other way to
                    // tell a parse error from a missing file.
                    Err(Error::Load { message, .. })
                        if message.contains("XML parse error") && !message.contains("XML_ERROR_FILE_") =>
                    {
                        Some(name.clone())
                    }
                    _ => None,
                }
            })
    }
}

/// The built-in file `name`, if there is one.
pub fn embedded(name: &str) -> Option<&'static [u8]> {
    EMBEDDED.iter().find(|(n, _)| *n == name).map(|(_, data)| *data)
}

/// The names of the built-in files, sorted.
pub fn embedded_names() -> impl Iterator<Item = &'static str> {
    EMBEDDED.iter().map(|(name, _)| *name)
}

fn is_xml(name: &str) -> bool {
    Path::new(name).extension().is_some_and(|e| e == "xml")
}

/// The `.xml` files of `dir`, sorted.
fn xml_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let io = |source| Error::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.file_name().and_then(|n| n.to_str()).is_some_and(is_xml) {
            paths.push(path);
        }
    }
    paths.sort();
    Ok(paths)
}

/// Writes the built-in tree into `dir` (made if missing), so that
/// `mujoco-simulate DIR/scene.xml` opens what the binary runs. A file there
/// that differs is `Error::WouldOverwrite` unless `overwrite`. Returns the
/// paths written.
pub fn export(dir: &Path, overwrite: bool) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    // Checked before anything is written, so that a refusal leaves the
    // directory as it was.
    if !overwrite {
        for (name, data) in EMBEDDED {
            let path = dir.join(name);
            if std::fs::read(&path).is_ok_and(|old| old != *data) {
                return Err(Error::WouldOverwrite { path });
            }
        }
    }
    EMBEDDED
        .iter()
        .map(|(name, data)| {
            let path = dir.join(name);
            std::fs::write(&path, data).map_err(|source| Error::Io {
                path: path.clone(),
                source,
            })?;
            Ok(path)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_tree_holds_the_stock_roots_and_the_world_ranges() {
        for name in [
            "scene.xml",
            "scene_pingpong.xml",
            "brain_seed.xml",
            "realistic.toml",
        ] {
            assert!(embedded(name).is_some_and(|d| !d.is_empty()), "{name}");
        }
        let names: Vec<_> = embedded_names().collect();
        assert!(names.is_sorted(), "{names:?}");
        let err = MjcfSource::Embedded.read("nope.xml").unwrap_err();
        assert!(err.to_string().contains("built-in mjcf/nope.xml"), "{err}");
    }

    #[test]
    fn the_xml_tree_holds_only_xml_files() {
        let vfs = MjcfSource::Embedded.xml_tree().unwrap();
        assert!(vfs.names().iter().all(|n| n.ends_with(".xml")));
        assert_eq!(vfs.names().len(), embedded_names().filter(|n| is_xml(n)).count());
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_it() {
        let err = MjcfSource::Dir("/nonexistent/mjcf".into())
            .xml_tree()
            .unwrap_err();
        assert!(
            matches!(&err, Error::Io { path, .. } if path == Path::new("/nonexistent/mjcf")),
            "{err:?}"
        );
    }

    #[test]
    fn export_refuses_to_overwrite_an_edited_file_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let edited = dir.path().join("cups.xml");
        std::fs::write(&edited, "<mujoco/>").unwrap();
        let err = export(dir.path(), false).unwrap_err();
        assert!(
            matches!(&err, Error::WouldOverwrite { path } if path == &edited),
            "{err:?}"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        let written = export(dir.path(), true).unwrap();
        assert_eq!(written.len(), embedded_names().count());
        assert_eq!(std::fs::read(&edited).unwrap(), embedded("cups.xml").unwrap());
        // A second export of the same tree is no overwrite.
        export(dir.path(), false).unwrap();
    }
}
