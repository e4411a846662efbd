//! Reading the files a command is given — method files, check specs, peer
//! tables — with a size cap, so that a device or a runaway file (`/dev/zero`)
//! is an error instead of a read that never ends.

use std::io::{self, Read};
use std::path::Path;

/// The largest input file read: 16 MiB, far above any tableau, spec or
/// peer table (the committed ones are a few kB).
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// The text of the file at `path`, at most [`MAX_INPUT_BYTES`] long.
///
/// ```
/// use std::io::Write;
/// let path = std::env::temp_dir().join("steplab-input-doc.toml");
/// std::fs::File::create(&path).unwrap().write_all(b"name = \"x\"").unwrap();
/// assert_eq!(steplab::input::read_capped(&path).unwrap(), "name = \"x\"");
/// # #[cfg(unix)]
/// assert!(steplab::input::read_capped(std::path::Path::new("/dev/zero")).is_err());
/// ```
pub fn read_capped(path: &Path) -> io::Result<String> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("it is larger than {} MiB", MAX_INPUT_BYTES >> 20),
        ));
    }
    String::from_utf8(bytes)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "it is not UTF-8 text"))
}

/// A number for a message or an output, exactly: the shortest text that
/// reads back to the same `f64`, in scientific notation below 1e-5 and from
/// 1e16, where plain decimals would spell out zeros (1e308 is `1e308`, not
/// 309 digits).
///
/// ```
/// use steplab::input::exact;
///
/// assert_eq!((exact(0.1), exact(1e308), exact(2.5e-7)), ("0.1".into(), "1e308".into(), "2.5e-7".into()));
/// ```
pub fn exact(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a.is_finite() && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
