//! Output files, each written whole or not at all: to a temporary file in the same
//! directory, then renamed over the target (rename is atomic on one file system).

use crate::error::CliError;
use std::fs;
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically, creating the directory if needed.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    write_atomically_with(path, |file| file.write_all(bytes))
}

/// [`csv_bytes`] streamed to `path` atomically: the same bytes, without the whole text in
/// memory first (a 10⁶-particle solution is about 230 MB of it).
pub fn write_csv_atomically<Rows, Row>(
    path: &Path,
    header: &[&str],
    rows: Rows,
) -> Result<(), CliError>
where
    Rows: IntoIterator<Item = Row>,
    Row: IntoIterator,
    Row::Item: AsRef<[u8]>,
{
    write_atomically_with(path, |file| {
        // Written a mebibyte at a time: a 10⁶-particle solution is 230 of them.
        let buffered = write_csv(
            std::io::BufWriter::with_capacity(1 << 20, file),
            header,
            rows,
        )?;
        buffered.into_inner().map(drop).map_err(|e| e.into_error())
    })
}

/// The CSV records `header`, then `rows`, written to `sink` (flushed and returned): the one
/// writer of [`csv_bytes`] and [`write_csv_atomically`].
fn write_csv<W, Rows, Row>(sink: W, header: &[&str], rows: Rows) -> std::io::Result<W>
where
    W: Write,
    Rows: IntoIterator<Item = Row>,
    Row: IntoIterator,
    Row::Item: AsRef<[u8]>,
{
    let mut writer = csv::Writer::from_writer(sink);
    writer.write_record(header)?;
    for row in rows {
        writer.write_record(row)?;
    }
    writer.into_inner().map_err(|e| e.into_error())
}

/// Writes to `path` atomically what `write` writes to the file, creating the directory if
/// needed: to a temporary file in the same directory, synced, then renamed over `path`.
fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&mut fs::File) -> std::io::Result<()>,
) -> Result<(), CliError> {
    let io = |source| CliError::Io {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            fs::create_dir_all(dir).map_err(io)?;
        }
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut file = fs::File::create(&temporary)?;
        write(&mut file)?;
        file.sync_all()?;
        fs::rename(&temporary, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result.map_err(io)
}

/// CSV text with a header and rows of already formatted fields (rows of strings, or a
/// [`Table`](crate::table::Table)).
pub fn csv_bytes<Rows, Row>(header: &[&str], rows: Rows) -> Vec<u8>
where
    Rows: IntoIterator<Item = Row>,
    Row: IntoIterator,
    Row::Item: AsRef<[u8]>,
{
    write_csv(Vec::new(), header, rows).expect("writing to memory")
}
