//! Opening input files: the one way every reader (records, structures, scenarios, sweeps,
//! benchmark data) gets a file's content. Only a regular file is read (a FIFO, a device, a
//! socket or a folder is refused with a message naming what it is, and a FIFO is never waited
//! on), and its size is checked against the memory budget ([`crate::budget`]) before a byte is
//! read; the read itself stops one byte past the budget, so a file that grows while it is read
//! (or one whose size the system does not report, as in `/proc`) is refused too.

use std::fs::{File, Metadata};
use std::io::{Error, ErrorKind, Read as _};
use std::path::Path;

/// What a path that is not a regular file is, for the refusal message.
#[must_use]
pub fn kind_of(metadata: &Metadata) -> &'static str {
    let t = metadata.file_type();
    if t.is_file() {
        return "a regular file";
    }
    if t.is_dir() {
        return "a folder";
    }
    if t.is_symlink() {
        return "a symbolic link";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

fn not_regular(metadata: &Metadata) -> Error {
    Error::new(ErrorKind::InvalidInput, format!("is {}, not a regular file", kind_of(metadata)))
}

/// Opens `path` for reading if it is a regular file (a symbolic link to one is followed),
/// with its size in bytes. Never blocks: the open is non-blocking on Unix, so a FIFO swapped
/// in after the check is refused by the second check instead of waited on.
///
/// # Errors
///
/// The path cannot be opened, or is not a regular file (the message names what it is).
pub fn open_regular(path: &Path) -> Result<(File, u64), Error> {
    let before = std::fs::metadata(path)?;
    if !before.is_file() {
        return Err(not_regular(&before));
    }
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt as _;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path)?;
    let metadata = file.metadata()?;
    if !metadata.is_file() {
        return Err(not_regular(&metadata));
    }
    Ok((file, metadata.len()))
}

/// The whole content of the regular file `path`, refused before reading when its size exceeds
/// the memory budget.
///
/// # Errors
///
/// As [`open_regular`], or the file is larger than the budget (the message gives both).
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, Error> {
    let (file, len) = open_regular(path)?;
    let limit = crate::budget::limit_bytes();
    let too_large = |bytes: u128| {
        let e = crate::budget::check(bytes, || format!("reading a file of {bytes} bytes")).err();
        e.map(|e| Error::new(ErrorKind::InvalidInput, e.to_string()))
    };
    if let Some(e) = too_large(u128::from(len)) {
        return Err(e);
    }
    let mut bytes = Vec::with_capacity(usize::try_from(len).unwrap_or(0));
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if let Some(e) = too_large(bytes.len() as u128) {
        return Err(e);
    }
    Ok(bytes)
}

/// The whole content of the regular file `path` as UTF-8 text (a leading byte-order mark dropped), with the checks of
/// [`read_bytes`].
///
/// # Errors
///
/// As [`read_bytes`], or the content is not UTF-8.
pub fn read_text(path: &Path) -> Result<String, Error> {
    let mut text = String::from_utf8(read_bytes(path)?)
        .map_err(|_| Error::new(ErrorKind::InvalidData, "stream did not contain valid UTF-8"))?;
    // A byte-order mark (editors on Windows write one) is not text: RON and CSV parsers reject it.
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("rild-input-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_byte_order_mark_is_dropped() {
        let dir = scratch("bom");
        let file = dir.join("a.ron");
        std::fs::write(&file, "\u{feff}(x: 1)").unwrap();
        assert_eq!(read_text(&file).unwrap(), "(x: 1)");
        std::fs::write(&file, "(x: \u{feff})").unwrap();
        assert_eq!(read_text(&file).unwrap(), "(x: \u{feff})", "only a leading mark is dropped");
    }

    #[test]
    fn only_regular_files_are_read_and_each_other_kind_is_named() {
        let dir = scratch("kinds");
        let file = dir.join("a.txt");
        std::fs::write(&file, "text").unwrap();
        assert_eq!(read_text(&file).unwrap(), "text");
        let folder = read_text(&dir).unwrap_err().to_string();
        assert!(folder.contains("is a folder"), "{folder}");
        #[cfg(unix)]
        {
            let device = read_text(Path::new("/dev/zero")).unwrap_err().to_string();
            assert!(device.contains("character device"), "{device}");
            // A FIFO with no writer: an ordinary open would block here for ever.
            let fifo = dir.join("fifo");
            let status = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
            assert!(status.success());
            let refused = read_text(&fifo).unwrap_err().to_string();
            assert!(refused.contains("FIFO"), "{refused}");
            let link = dir.join("loop");
            std::os::unix::fs::symlink(&link, &link).unwrap();
            assert!(read_text(&link).is_err());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_larger_than_the_budget_is_refused_before_it_is_read() {
        let dir = scratch("size");
        let file = dir.join("sparse.bin");
        // A sparse file of 5 GiB: its blocks are never written, so only reading it costs.
        std::fs::File::create(&file).unwrap().set_len(5 << 30).unwrap();
        let err = read_bytes(&file).unwrap_err().to_string();
        assert!(err.contains("5368709120 bytes") && err.contains("memory budget"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
