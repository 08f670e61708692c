//! Files the command writes. Nothing the user has is replaced without `--force`, nothing is written
//! through a symbolic link, and no reader ever sees a half-written file: each output is written to
//! a new temporary file beside it and renamed into place.

use anyhow::{Context, bail};
use std::io::Write;
use std::path::{Component, Path, PathBuf};

/// Refuses, before any work is done, to write `path` when something is there already (a link, even
/// a dangling one, included) unless `force`; and, even with `force`, when it is a folder.
pub(crate) fn refuse_overwrite(path: &Path, force: bool) -> anyhow::Result<()> {
    // Not `exists()`: it follows a link, and would call a dangling one free.
    let Ok(meta) = std::fs::symlink_metadata(path) else {
        return Ok(());
    };
    if meta.is_dir() {
        bail!("{}: is a folder; name a file to write", path.display());
    }
    if !force {
        let what = if meta.file_type().is_symlink() {
            "is a symbolic link"
        } else {
            "already exists"
        };
        bail!(
            "{}: {what}; not overwriting it (pass --force to replace it{})",
            path.display(),
            if meta.file_type().is_symlink() {
                "; the link itself is replaced, never the file it points to"
            } else {
                ""
            }
        );
    }
    Ok(())
}

/// Writes `contents` to `path` by a rename of a finished temporary file in the same folder. A link
/// at `path` is replaced by the file (with `force`; `refuse_overwrite` has been asked before), and
/// what it pointed to is left alone; without `force` nothing that appeared meanwhile is replaced.
pub(crate) fn write_file(path: &Path, contents: &[u8], force: bool) -> anyhow::Result<()> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let cannot = || format!("{}: cannot write", path.display());
    let mut builder = tempfile::Builder::new();
    builder.prefix(".handeye-");
    // As any tool's output: readable as the umask allows (a camera file read by a ROS node run as
    // another user), not the private 0600 of a temporary file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut temporary = builder.tempfile_in(folder).with_context(cannot)?;
    temporary
        .write_all(contents)
        .and_then(|_| temporary.as_file().sync_all())
        .with_context(cannot)?;
    if force {
        temporary.persist(path).map_err(|e| e.error).with_context(cannot)?;
    } else {
        temporary
            .persist_noclobber(path)
            .map_err(|e| e.error)
            .with_context(|| format!("{}: appeared while writing; not overwriting it", path.display()))?;
    }
    Ok(())
}

/// Whether two outputs are one file under two spellings (`out/a.csv`, `out/../out/a.csv`, a link
/// to the folder): their folders resolved where they exist, folded by hand where they do not yet.
pub(crate) fn same_file(a: &Path, b: &Path) -> bool {
    fn resolved(p: &Path) -> Option<PathBuf> {
        let name = p.file_name()?;
        let folder = match p.parent() {
            Some(q) if !q.as_os_str().is_empty() => q,
            _ => Path::new("."),
        };
        let folder = std::fs::canonicalize(folder).ok().or_else(|| {
            let absolute = std::path::absolute(folder).ok()?;
            let mut folded = PathBuf::new();
            for c in absolute.components() {
                match c {
                    Component::ParentDir => {
                        folded.pop();
                    }
                    Component::CurDir => {}
                    other => folded.push(other),
                }
            }
            Some(folded)
        })?;
        Some(folder.join(name))
    }
    a == b || matches!((resolved(a), resolved(b)), (Some(x), Some(y)) if x == y)
}
