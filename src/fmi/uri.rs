//! fmuResourceLocation: file URIs (RFC 8089) to paths.

use std::path::PathBuf;

fn hex(b: u8) -> Option<u8> {
    match b {
        b'0'..=b'9' => Some(b - b'0'),
        b'a'..=b'f' => Some(b - b'a' + 10),
        b'A'..=b'F' => Some(b - b'A' + 10),
        _ => None,
    }
}

/// A resource location that is not a local file URI.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UriError {
    #[error("'{0}' is not a URI (no scheme)")]
    NoScheme(String),
    #[error("'{uri}' has scheme '{scheme}'; only file URIs are supported")]
    Scheme { uri: String, scheme: String },
    #[error("'{0}' has no path after the host")]
    NoPath(String),
    #[error("'{uri}' names the host '{host}'; only local files are supported")]
    Host { uri: String, host: String },
    #[error("'{0}' does not hold an absolute path")]
    NotAbsolute(String),
    #[error("'{0}' has a query or fragment ('?' and '#' must be percent-encoded)")]
    QueryOrFragment(String),
    #[error("'{uri}' has a bad percent escape at byte {at}")]
    BadEscape { uri: String, at: usize },
    #[error("'{0}' decodes to a path with a NUL byte")]
    Nul(String),
    #[error("'{0}' decodes to a path that is not UTF-8 (Windows paths are Unicode)")]
    NotUtf8(String),
}

/// Decodes `file:///abs/path`, `file:/abs/path` or `file://localhost/abs/path`,
/// percent-encoded (UTF-8 for non-ASCII) or not, into a path. A host other
/// than localhost, another scheme, a relative path, a query or fragment and
/// a bad percent escape are errors.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, UriError> {
    let own = || uri.to_string();
    let scheme_end = uri.find(':').ok_or_else(|| UriError::NoScheme(own()))?;
    let scheme = &uri[..scheme_end];
    if !scheme.eq_ignore_ascii_case("file") {
        return Err(UriError::Scheme { uri: own(), scheme: scheme.to_string() });
    }
    let rest = &uri[scheme_end + 1..];
    let path = if let Some(after) = rest.strip_prefix("//") {
        let slash = after.find('/').ok_or_else(|| UriError::NoPath(own()))?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(UriError::Host { uri: own(), host: host.to_string() });
        }
        &after[slash..]
    } else if rest.starts_with('/') {
        rest
    } else {
        return Err(UriError::NotAbsolute(own()));
    };
    if path.contains('?') || path.contains('#') {
        return Err(UriError::QueryOrFragment(own()));
    }
    let b = path.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            match (b.get(i + 1).and_then(|&c| hex(c)), b.get(i + 2).and_then(|&c| hex(c))) {
                (Some(h), Some(l)) => out.push(h * 16 + l),
                _ => return Err(UriError::BadEscape { uri: own(), at: i }),
            }
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    if out.contains(&0) {
        return Err(UriError::Nul(own()));
    }
    decoded_path(out).ok_or_else(|| UriError::NotUtf8(own()))
}

/// The decoded bytes as a path: on Unix the bytes themselves.
#[cfg(unix)]
fn decoded_path(bytes: Vec<u8>) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStringExt;
    Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

/// The decoded bytes as a path: on Windows UTF-8 text, with the drive
/// letter's leading slash dropped (`/C:/x` is `C:/x`, RFC 8089 E.2).
#[cfg(not(unix))]
fn decoded_path(bytes: Vec<u8>) -> Option<PathBuf> {
    String::from_utf8(bytes).ok().map(|s| PathBuf::from(drive_path(&s)))
}

/// `/C:/x` -> `C:/x`; any other path unchanged.
#[cfg(any(not(unix), test))]
fn drive_path(s: &str) -> &str {
    match s.as_bytes() {
        [b'/', d, b':', ..] if d.is_ascii_alphabetic() => &s[1..],
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        assert_eq!(file_uri_to_path("file:///tmp/a%20b/%C3%A4").unwrap(), PathBuf::from("/tmp/a b/\u{e4}"));
        assert_eq!(file_uri_to_path("file:/tmp/a b/\u{e4}/").unwrap(), PathBuf::from("/tmp/a b/\u{e4}/"));
        assert_eq!(file_uri_to_path("FILE://localhost/x").unwrap(), PathBuf::from("/x"));
        assert!(file_uri_to_path("http://example.com/x").is_err());
        assert!(file_uri_to_path("file://server/share").is_err());
        assert!(file_uri_to_path("file:///tmp/%zz").is_err());
        assert!(file_uri_to_path("file:///tmp/%4").is_err());
        assert!(file_uri_to_path("file:relative/path").is_err());
        assert!(file_uri_to_path("/tmp/no/scheme").is_err());
        assert!(file_uri_to_path("file:///tmp/%00").is_err());
    }

    #[test]
    fn windows_drive_letters_lose_the_leading_slash() {
        assert_eq!(drive_path("/C:/Program Files/fmu/resources"), "C:/Program Files/fmu/resources");
        assert_eq!(drive_path("/z:/x"), "z:/x");
        assert_eq!(drive_path("/tmp/C:/x"), "/tmp/C:/x");
        assert_eq!(drive_path("/1:/x"), "/1:/x");
    }
}
