//! Where the files a scenario names may lie, and how much of their text an error may echo.
//!
//! A scenario may come from someone else (a shared sweep service): a profile path is therefore
//! refused unless it lies inside the scenario file's folder (or a folder below it), after `..`
//! and symbolic links are resolved, unless the user allows paths outside it explicitly
//! (`--allow-outside-paths`). Scenario and sweep files are read only when they are regular
//! files, at most [`MAX_INPUT_BYTES`] of them ([`read_input`]): a FIFO or `/dev/zero` is refused,
//! not read forever.

use std::path::{Component, Path, PathBuf};

/// The most bytes a scenario or sweep file may hold: 64 MiB.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Why a scenario or sweep file was not read (the message leaves out the path, which the
/// caller names).
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file could not be opened or read.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The path is a folder.
    #[error("is a folder")]
    Folder,
    /// The path is a FIFO, a device or a socket.
    #[error("is not a regular file (a FIFO, a device or a socket)")]
    NotRegular,
    /// The file is larger than [`MAX_INPUT_BYTES`] (its size where the metadata tells it).
    #[error("{}", too_large(*.0))]
    TooLarge(Option<u64>),
}

fn too_large(bytes: Option<u64>) -> String {
    match bytes {
        Some(n) => format!("holds {n} bytes, more than the {MAX_INPUT_BYTES} allowed"),
        None => format!("holds more than the {MAX_INPUT_BYTES} bytes allowed"),
    }
}

/// A regular file of at most [`MAX_INPUT_BYTES`], by its metadata.
fn check_regular(meta: &std::fs::Metadata) -> Result<(), InputError> {
    if meta.is_dir() {
        return Err(InputError::Folder);
    }
    if !meta.is_file() {
        return Err(InputError::NotRegular);
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(InputError::TooLarge(Some(meta.len())));
    }
    Ok(())
}

/// The text of the scenario or sweep file `path`: a regular file (not a FIFO, device or
/// folder, which are refused before they are opened, and again on what was opened) of at most
/// [`MAX_INPUT_BYTES`].
pub fn read_input(path: &Path) -> Result<String, InputError> {
    check_regular(&std::fs::metadata(path)?)?;
    let file = std::fs::File::open(path)?;
    check_regular(&file.metadata()?)?;
    let mut text = String::new();
    std::io::Read::read_to_string(
        &mut std::io::Read::take(file, MAX_INPUT_BYTES + 1),
        &mut text,
    )?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(InputError::TooLarge(None));
    }
    Ok(text)
}

/// Why a path a scenario names is refused: the message for its field.
pub fn outside(profile: &Path, folder: &Path) -> Option<String> {
    let folder_shown = if folder.as_os_str().is_empty() {
        Path::new(".")
    } else {
        folder
    };
    let refuse = || {
        Some(format!(
            "{} lies outside the scenario's folder {}: give a path inside it, or allow paths outside it explicitly (`--allow-outside-paths`)",
            profile.display(),
            folder_shown.display()
        ))
    };
    // Lexically first, so that nothing outside is touched (not even to see whether it exists).
    let (Some(file), Some(base)) = (absolute_lexical(profile), absolute_lexical(folder_shown))
    else {
        return refuse();
    };
    if !file.starts_with(&base) {
        return refuse();
    }
    // Then with links resolved: a link inside the folder may point anywhere. A file that does
    // not exist is left to the read's own error.
    match (
        std::fs::canonicalize(profile),
        std::fs::canonicalize(folder_shown),
    ) {
        (Ok(file), Ok(base)) if !file.starts_with(&base) => refuse(),
        _ => None,
    }
}

/// `path` made absolute against the working folder with `.` and `..` removed as text.
fn absolute_lexical(path: &Path) -> Option<PathBuf> {
    let absolute = std::path::absolute(path).ok()?;
    let mut out = PathBuf::new();
    for part in absolute.components() {
        match part {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_below_the_folder_pass_and_others_are_refused() {
        let dir = std::env::temp_dir().join(format!("wb-paths-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        assert_eq!(outside(&dir.join("sub/p.csv"), &dir), None);
        assert_eq!(outside(&dir.join("p.csv"), &dir), None);
        let up = outside(&dir.join("sub/../../p.csv"), &dir).expect("refused");
        assert!(up.contains("outside the scenario's folder"), "{up}");
        assert!(outside(Path::new("/etc/passwd"), &dir).is_some());
        #[cfg(unix)]
        {
            let link = dir.join("sub/link.csv");
            let _ = std::fs::remove_file(&link);
            std::os::unix::fs::symlink("/etc/hostname", &link).unwrap();
            assert!(outside(&link, &dir).is_some(), "a link leading out");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
