//! Reading the text files users name (URDF files, DH tables, the CLI's JSON inputs) with a size
//! limit: a file is read only when it is a regular file no larger than the limit, so that
//! `/dev/zero`, a FIFO or a 10 GB file is refused at once instead of filling memory.

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// The default limit on an input file's size (bytes): 256 MiB, far above any robot description
/// or batch input in use (example-robot-data's largest URDF is 0.6 MB).
pub const DEFAULT_MAX_FILE_BYTES: u64 = 256 * 1024 * 1024;

/// The bytes of the file at `path`, if it is a regular file of at most `max_bytes` bytes.
///
/// # Errors
/// As [`read_text_file`], without the UTF-8 check.
pub fn read_file_bytes(path: &Path, max_bytes: u64) -> Result<Vec<u8>> {
    let shown = || path.display().to_string();
    let io =
        |e: std::io::Error| Error::Io { path: shown(), message: format!("cannot be read: {e}") };
    let metadata = std::fs::metadata(path).map_err(io)?;
    if !metadata.is_file() {
        return Err(Error::NotAFile { path: shown(), kind: file_kind(&metadata) });
    }
    if metadata.len() > max_bytes {
        return Err(Error::FileTooLarge { path: shown(), bytes: metadata.len(), limit: max_bytes });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(usize::try_from(metadata.len()).unwrap_or(0));
    // One byte past the limit tells a file that grew (or reported no size) from one that fits.
    file.take(max_bytes.saturating_add(1)).read_to_end(&mut bytes).map_err(io)?;
    let read = bytes.len() as u64;
    if read > max_bytes {
        return Err(Error::FileTooLarge { path: shown(), bytes: read, limit: max_bytes });
    }
    Ok(bytes)
}

/// The text of the file at `path`, if it is a regular file of at most `max_bytes` bytes holding
/// UTF-8. A leading byte-order mark (U+FEFF, as some Windows editors write) is dropped.
///
/// # Errors
/// [`Error::Io`] if the file cannot be opened or read or is not UTF-8; [`Error::NotAFile`] for a
/// directory, FIFO, socket or device; [`Error::FileTooLarge`] above `max_bytes` (also when the
/// size is only found while reading, as for files of `/proc`).
pub fn read_text_file(path: &Path, max_bytes: u64) -> Result<String> {
    let shown = || path.display().to_string();
    let bytes = read_file_bytes(path, max_bytes)?;
    let mut text = String::from_utf8(bytes)
        .map_err(|e| Error::Io { path: shown(), message: format!("not UTF-8 text: {e}") })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// What a path that is not a regular file is, for messages.
pub(crate) fn file_kind(metadata: &std::fs::Metadata) -> &'static str {
    let t = metadata.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
    }
    "not a regular file"
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("linkwork-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    }

    #[test]
    fn regular_files_within_the_limit_are_read_and_a_byte_order_mark_is_dropped() {
        let path = temp("bom.json", "\u{feff}{\"a\": 1}".as_bytes());
        assert_eq!(read_text_file(&path, 100).unwrap(), "{\"a\": 1}");
        let path = temp("plain.txt", b"0123456789");
        assert_eq!(read_text_file(&path, 10).unwrap(), "0123456789");
    }

    #[test]
    fn files_above_the_limit_devices_and_directories_are_refused_by_name() {
        let path = temp("big.txt", b"0123456789");
        let e = read_text_file(&path, 9).unwrap_err();
        assert!(matches!(e, Error::FileTooLarge { bytes: 10, limit: 9, .. }), "{e}");
        assert!(e.to_string().contains("10 bytes exceed the input limit of 9 bytes"), "{e}");
        let dir = path.parent().unwrap();
        let e = read_text_file(dir, 100).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        #[cfg(unix)]
        {
            let e = read_text_file(Path::new("/dev/zero"), 100).unwrap_err();
            assert!(e.to_string().contains("a character device"), "{e}");
        }
        let e = read_text_file(&dir.join("missing.urdf"), 100).unwrap_err();
        assert!(matches!(e, Error::Io { .. }), "{e}");
    }

    #[test]
    fn files_that_are_not_utf8_are_named() {
        let path = temp("latin1.txt", &[0x61, 0xe9, 0x62]);
        let e = read_text_file(&path, 100).unwrap_err();
        assert!(e.to_string().contains("not UTF-8"), "{e}");
    }
}
