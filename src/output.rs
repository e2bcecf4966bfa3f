//! Safe output files: write to a temporary file beside the target, then rename.
//!
//! A crash, a Ctrl-C or an error before [`AtomicFile::commit`] never leaves a half-written
//! file in place of a good one: the temporary file is removed when the writer is dropped
//! without being committed, and the previous file at the target path is left untouched.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Errors while writing an output file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The output path's extension names no format that this writer knows.
    #[error("{path}: unknown output extension {ext:?}; expected one of {expected}")]
    UnknownExtension {
        /// The output path.
        path: PathBuf,
        /// The extension found (empty when there is none).
        ext: String,
        /// The extensions accepted, for the message.
        expected: String,
    },
    /// An I/O error on a named path.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
}

impl crate::ErrorClass for OutputError {
    fn is_bad_input(&self) -> bool {
        matches!(self, OutputError::UnknownExtension { .. })
    }
}

/// A file being written at a temporary path, renamed onto its target by [`commit`](Self::commit).
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Start writing `target`. Creates the parent directory if needed.
    pub fn create(target: impl AsRef<Path>) -> Result<Self, OutputError> {
        let target = target.as_ref().to_path_buf();
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&dir).map_err(|source| OutputError::Io {
            path: dir.clone(),
            source,
        })?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "output".into());
        let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
        let file = File::create(&tmp).map_err(|source| OutputError::Io {
            path: tmp.clone(),
            source,
        })?;
        Ok(Self {
            target,
            tmp,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// The temporary path being written (for libraries that insist on writing by path).
    pub fn tmp_path(&self) -> &Path {
        &self.tmp
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flush, sync and rename the temporary file onto the target.
    pub fn commit(mut self) -> Result<(), OutputError> {
        if let Some(w) = self.writer.take() {
            let file = w.into_inner().map_err(|e| OutputError::Io {
                path: self.tmp.clone(),
                source: e.into_error(),
            })?;
            file.sync_all().map_err(|source| OutputError::Io {
                path: self.tmp.clone(),
                source,
            })?;
        }
        fs::rename(&self.tmp, &self.target).map_err(|source| OutputError::Io {
            path: self.target.clone(),
            source,
        })
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer
            .as_mut()
            .ok_or_else(|| io::Error::other("AtomicFile already committed"))?
            .write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        match self.writer.as_mut() {
            Some(w) => w.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Not committed: remove the temporary file, leave the target as it was.
        self.writer.take();
        let _ = fs::remove_file(&self.tmp);
    }
}

/// Write `bytes` to `target` atomically.
pub fn write_atomic(target: impl AsRef<Path>, bytes: &[u8]) -> Result<(), OutputError> {
    let mut f = AtomicFile::create(target)?;
    f.write_all(bytes).map_err(|source| OutputError::Io {
        path: f.tmp_path().to_path_buf(),
        source,
    })?;
    f.commit()
}

/// Write to `target` atomically through a closure that receives the temporary *path*
/// (for writers such as NetCDF that create the file themselves). The temporary file is
/// removed if the closure fails.
pub fn write_atomic_with_path<E>(
    target: impl AsRef<Path>,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E>
where
    E: From<OutputError>,
{
    let mut f = AtomicFile::create(target)?;
    // Close our handle: the closure writes the file by path.
    f.writer.take();
    write(f.tmp_path())?;
    f.commit()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncommitted_file_leaves_target_untouched() {
        let dir = std::env::temp_dir().join(format!("surfbreak-out-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("a.txt");
        fs::write(&target, b"good").unwrap();
        {
            let mut f = AtomicFile::create(&target).unwrap();
            f.write_all(b"half").unwrap();
            // dropped without commit
        }
        assert_eq!(fs::read(&target).unwrap(), b"good");
        let leftovers: Vec<_> = fs::read_dir(&dir).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "temporary file was not removed");
        write_atomic(&target, b"new").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"new");
        fs::remove_dir_all(&dir).unwrap();
    }
}
