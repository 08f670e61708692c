//! Files the command writes. Nothing the user has is replaced without `--force`, nothing is written
//! through a symbolic link, and no reader ever sees a half-written file: each output is written to
//! a new temporary file beside it and renamed into place.

use std::path::{Component, Path, PathBuf};

/// An output refused, as the command line says how to ask for a replacement.
pub(crate) fn spelled(e: handeye_io::OutputError) -> anyhow::Error {
    match &e {
        handeye_io::OutputError::Exists { link, .. } => anyhow::anyhow!(
            "{e} (pass --force to replace it{})",
            if *link {
                "; the link itself is replaced, never the file it points to"
            } else {
                ""
            }
        ),
        _ => e.into(),
    }
}

/// Refuses, before any work is done, to write `path` when something is there already (a link, even
/// a dangling one, included) unless `force`; and, even with `force`, when it is a folder.
pub(crate) fn refuse_overwrite(path: &Path, force: bool) -> anyhow::Result<()> {
    handeye_io::refuse_overwrite(path, force).map_err(spelled)
}

/// Writes `contents` to `path` by a rename of a finished temporary file beside it
/// ([`handeye_io::write_new`]).
pub(crate) fn write_file(path: &Path, contents: &[u8], force: bool) -> anyhow::Result<()> {
    handeye_io::write_new(path, contents, force).map_err(spelled)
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
