//! The plots of the `wbsph` tool: line and point panels ([`lines::draw`], SVG and PNG) and
//! maps of a field over a planar particle cloud ([`maps::draw_maps`], PNG), each file written
//! whole or not at all (drawn into a temporary file, then renamed).
//!
//! Everything here is in f64, at the edge of the tool: the numerics hand over their values
//! converted. The crate has no dependency on the numerics, so that what plotters' generic
//! drawing code costs to compile is paid once, not again after every change in the library.

#![warn(missing_docs)]

use std::path::{Path, PathBuf};

/// Line and point plots.
pub mod lines;
/// Maps over planar clouds.
pub mod maps;

/// A plot that could not be drawn: the file, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("cannot draw {path}: {reason}")]
pub struct PlotError {
    /// The file.
    pub path: PathBuf,
    /// The cause.
    pub reason: String,
}

/// Draws a file whole or not at all: `draw` writes into a temporary file beside `path` (its
/// extension kept: the bitmap backend picks the image format from it), which is renamed to
/// `path` once drawn and removed otherwise. The font and the directory are made ready first.
fn write_whole(
    path: &Path,
    draw: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), PlotError> {
    let fail = |reason: String| PlotError {
        path: path.to_path_buf(),
        reason,
    };
    lines::font_ready().map_err(fail)?;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
    }
    let name = (path.file_stem())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let extension = (path.extension())
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".{name}.tmp-{}.{extension}", std::process::id()));
    match draw(&temporary)
        .and_then(|()| std::fs::rename(&temporary, path).map_err(|e| e.to_string()))
    {
        Ok(()) => Ok(()),
        Err(reason) => {
            let _ = std::fs::remove_file(&temporary);
            Err(fail(reason))
        }
    }
}
