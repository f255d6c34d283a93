//! Why a report could not be written (a module of its own, so that the
//! study's errors can name it without depending on the report).

use std::path::PathBuf;

/// Why the report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("{}: cannot create the output folder: {source}", .path.display())]
    Folder { path: PathBuf, source: std::io::Error },
    #[error("{}: {source}", .path.display())]
    Write { path: PathBuf, source: std::io::Error },
}
