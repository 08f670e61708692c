//! Files the front ends write. Nothing the user has is replaced unless asked, nothing is written
//! through a symbolic link, and no reader ever sees a half-written file: each output is written to
//! a new temporary file beside it and renamed into place.

use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why an output was not written. Each front end adds how to ask for a replacement.
#[derive(Debug, Error)]
pub enum OutputError {
    /// A folder stands where the file would go.
    #[error("{}: is a folder; name a file to write", .0.display())]
    IsFolder(PathBuf),
    /// Something is there already, and replacing was not asked for.
    #[error("{}: {}; not overwriting it", path.display(), if *link { "is a symbolic link" } else { "already exists" })]
    Exists {
        /// The output.
        path: PathBuf,
        /// Whether it is a link (replacing one replaces the link, never what it points to).
        link: bool,
    },
    /// Something appeared at the path while the output was being written.
    #[error("{}: appeared while writing; not overwriting it", .0.display())]
    Appeared(PathBuf),
    /// An output folder is a link: what it points to is not ours to fill.
    #[error("{}: is a symbolic link; name the folder itself", .0.display())]
    LinkedFolder(PathBuf),
    /// The system refused.
    #[error("{}: cannot write: {why}", path.display())]
    Cannot {
        /// The output.
        path: PathBuf,
        /// The system's reason.
        why: std::io::Error,
    },
}

/// Refuses, before any work is done, to write `path` when something is there already (a link, even
/// a dangling one, included) unless `replace`; and, even so, when it is a folder.
pub fn refuse_overwrite(path: &Path, replace: bool) -> Result<(), OutputError> {
    // Not `exists()`: it follows a link, and would call a dangling one free.
    let Ok(meta) = std::fs::symlink_metadata(path) else {
        return Ok(());
    };
    if meta.is_dir() {
        return Err(OutputError::IsFolder(path.to_path_buf()));
    }
    if !replace {
        return Err(OutputError::Exists {
            path: path.to_path_buf(),
            link: meta.file_type().is_symlink(),
        });
    }
    Ok(())
}

/// Creates an output folder (and its parents), refusing one that is a link.
pub fn output_folder(path: &Path) -> Result<(), OutputError> {
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
        return Err(OutputError::LinkedFolder(path.to_path_buf()));
    }
    std::fs::create_dir_all(path).map_err(|why| OutputError::Cannot {
        path: path.to_path_buf(),
        why,
    })
}

/// Writes `contents` to `path` by a rename of a finished temporary file in the same folder. A link
/// at `path` is replaced by the file (with `replace`; [`refuse_overwrite`] has been asked before),
/// and what it pointed to is left alone; without `replace` nothing that appeared meanwhile is
/// replaced.
pub fn write_new(path: &Path, contents: &[u8], replace: bool) -> Result<(), OutputError> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let cannot = |why| OutputError::Cannot {
        path: path.to_path_buf(),
        why,
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".handeye-");
    // As any tool's output: readable as the umask allows (a camera file read by a ROS node run as
    // another user), not the private 0600 of a temporary file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut temporary = builder.tempfile_in(folder).map_err(cannot)?;
    temporary
        .write_all(contents)
        .and_then(|_| temporary.as_file().sync_all())
        .map_err(cannot)?;
    if replace {
        temporary.persist(path).map_err(|e| cannot(e.error))?;
    } else {
        temporary
            .persist_noclobber(path)
            .map_err(|_| OutputError::Appeared(path.to_path_buf()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_is_refused_then_replaced_and_its_target_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.txt");
        std::fs::write(&target, "mine").unwrap();
        let link = dir.path().join("out.txt");
        #[cfg(unix)]
        std::os::unix::fs::symlink(&target, &link).unwrap();
        #[cfg(unix)]
        {
            assert!(matches!(
                refuse_overwrite(&link, false),
                Err(OutputError::Exists { link: true, .. })
            ));
            refuse_overwrite(&link, true).unwrap();
            write_new(&link, b"new", true).unwrap();
            assert_eq!(std::fs::read_to_string(&target).unwrap(), "mine");
            assert_eq!(std::fs::read_to_string(&link).unwrap(), "new");
            assert!(!std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        }
        assert!(matches!(
            refuse_overwrite(dir.path(), true),
            Err(OutputError::IsFolder(_))
        ));
        assert!(matches!(write_new(&target, b"x", false), Err(OutputError::Appeared(_))));
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "mine");
    }
}
