use std::fs::File;
use std::path::{Path, PathBuf};

/// An output file that is whole or absent: written at `<path>.partial` and renamed to `<path>`
/// by [`OutputFile::commit`]. Dropped uncommitted, it removes the partial file.
#[derive(Debug)]
pub struct OutputFile {
    path: PathBuf,
    partial: PathBuf,
    committed: bool,
}

impl OutputFile {
    /// Checks that `path` can be written, before anything runs, by creating the partial file.
    pub fn reserve(path: &Path) -> Result<Self, String> {
        if path.is_dir() {
            return Err(format!("{}: is a directory", path.display()));
        }
        let mut partial = path.as_os_str().to_owned();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        File::create(&partial).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            partial,
            committed: false,
        })
    }

    /// Where to write the content.
    pub fn partial_path(&self) -> &Path {
        &self.partial
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `text` whole and moves the file into place.
    pub fn write_text(self, text: &str) -> Result<(), String> {
        std::fs::write(&self.partial, text)
            .map_err(|e| format!("{}: cannot write: {e}", self.path.display()))?;
        self.commit()
    }

    /// Moves the complete file into place.
    pub fn commit(mut self) -> Result<(), String> {
        std::fs::rename(&self.partial, &self.path)
            .map_err(|e| format!("{}: cannot move into place: {e}", self.path.display()))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}
