//! MuJoCo's virtual file system (`mjVFS`): MJCF text held in memory, so
//! that a scene can be assembled from parts (and its includes resolved)
//! without writing files.

use super::sys;
use crate::error::{Error, Result};
use std::ffi::CString;
use std::ptr::NonNull;

/// An owned `mjVFS` and the copies of the files added to it.
pub struct Vfs {
    raw: NonNull<sys::mjVFS>,
    names: Vec<String>,
}

// SAFETY: the VFS is plain heap memory owned by this handle; MuJoCo only
// reads it during a load, which borrows the handle.
unsafe impl Send for Vfs {}
// SAFETY: `&Vfs` only reads (loads); adding a file takes `&mut self`.
unsafe impl Sync for Vfs {}

impl Vfs {
    /// An empty file system.
    pub fn new() -> Result<Vfs> {
        // SAFETY: no preconditions; returns NULL only when out of memory.
        let raw = unsafe { sys::bp_vfs_new() };
        let raw = NonNull::new(raw).ok_or_else(|| Error::Mujoco {
            call: "mj_defaultVFS",
            message: "out of memory for a virtual file system".into(),
        })?;
        Ok(Vfs {
            raw,
            names: Vec::new(),
        })
    }

    /// Adds a copy of `data` as file `name` (a bare file name, as includes
    /// name them).
    pub fn add(&mut self, name: &str, data: &[u8]) -> Result<()> {
        let refused = |reason: &str| Error::Load {
            path: name.into(),
            message: format!("cannot add it to the virtual file system: {reason}"),
        };
        if name.len() >= sys::mjMAXVFSNAME as usize {
            return Err(refused("name too long"));
        }
        let size = i32::try_from(data.len()).map_err(|_| refused("larger than 2 GiB"))?;
        let c_name = CString::new(name).map_err(|_| refused("name contains a NUL byte"))?;
        // SAFETY: `self.raw` is a live VFS; `c_name` is a C string and `data`
        // holds `size` readable bytes, which MuJoCo copies.
        let code = unsafe { sys::bp_vfs_add(self.raw.as_ptr(), c_name.as_ptr(), data.as_ptr().cast(), size) };
        match code {
            0 => {
                self.names.push(name.to_owned());
                Ok(())
            }
            1 => Err(refused("it is full")),
            _ => Err(refused("a file of that name is already there")),
        }
    }

    /// The names of the files, in the order they were added.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub(super) fn as_ptr(&self) -> *const sys::mjVFS {
        self.raw.as_ptr()
    }
}

impl Drop for Vfs {
    fn drop(&mut self) {
        // SAFETY: `self.raw` came from `bp_vfs_new` and is freed once, here.
        unsafe { sys::bp_vfs_free(self.raw.as_ptr()) }
    }
}

impl std::fmt::Debug for Vfs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Vfs").field("files", &self.names).finish()
    }
}
