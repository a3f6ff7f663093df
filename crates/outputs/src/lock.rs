//! The output folder's lock file: who holds it (pid, and its place: host, boot and pid
//! namespace) and when a stale one may be taken over (only when its holder is proven gone).

use std::io::Write as _;
use std::path::Path;
use washboard_error::Error;

/// Where a process runs, as far as its lock must tell: the host name, the kernel's boot id and
/// the pid namespace (`/proc/sys/kernel/hostname`, `/proc/sys/kernel/random/boot_id`, the link
/// `/proc/self/ns/pid`). Two processes with the same place share one pid space, so a pid of the
/// same place that `/proc` does not list is a process that is gone; on another host, after a
/// reboot or in another container the pid says nothing. `None` where any part is unknown (no
/// `/proc`): such a lock is never taken over automatically.
pub(crate) fn place() -> Option<String> {
    let read = |p: &str| {
        std::fs::read_to_string(p)
            .ok()
            .map(|s| s.trim().to_string())
    };
    let host = read("/proc/sys/kernel/hostname")?;
    let boot = read("/proc/sys/kernel/random/boot_id")?;
    let namespace = std::fs::read_link("/proc/self/ns/pid").ok()?;
    Some(format!("{host} {boot} {}", namespace.display()))
}

/// What this process writes into its lock file.
pub(crate) fn lock_contents() -> String {
    let command: Vec<String> = std::env::args().collect();
    let started = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    format!(
        "pid {}\nplace {}\ncommand {}\nstarted {started}\n",
        std::process::id(),
        place().unwrap_or_else(|| "unknown".into()),
        command.join(" ")
    )
}

/// The process id recorded in a lock file's text.
pub(crate) fn lock_pid(text: &str) -> Option<u32> {
    text.lines()
        .find_map(|l| l.strip_prefix("pid "))
        .and_then(|p| p.trim().parse().ok())
}

/// The place (see [`place`]) recorded in a lock file's text.
pub(crate) fn lock_place(text: &str) -> Option<&str> {
    text.lines().find_map(|l| l.strip_prefix("place "))
}

/// Whether the holder of a lock with `text` is proven gone: its place is this process's place
/// (same host, boot and pid namespace) and `/proc` does not list its pid. A lock from another
/// host, boot or container, or without a place (an older washboard), is never proven gone.
pub(crate) fn holder_gone(text: &str) -> bool {
    let (Some(pid), Some(theirs), Some(ours)) = (lock_pid(text), lock_place(text), place()) else {
        return false;
    };
    theirs == ours && !Path::new("/proc").join(pid.to_string()).exists()
}

/// Creates the lock file, taking over a stale one once.
pub(crate) fn take_lock(lock: &Path) -> Result<(), Error> {
    let create = || {
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(lock)
            .and_then(|mut f| f.write_all(lock_contents().as_bytes()))
    };
    let busy = |text: &str| Error::OutputInUse {
        dir: lock.parent().unwrap_or(lock).to_path_buf(),
        holder: text.trim().replace('\n', "; "),
        lock: lock.to_path_buf(),
    };
    match create() {
        Ok(()) => return Ok(()),
        Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => {
            return Err(Error::io(lock, e));
        }
        Err(_) => {}
    }
    let text = std::fs::read_to_string(lock).unwrap_or_default();
    match holder_gone(&text) {
        true => {
            // Stale: remove it only if it still is the same stale lock, then race for it.
            if std::fs::read_to_string(lock).unwrap_or_default() == text {
                let _ = std::fs::remove_file(lock);
            }
            match create() {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    Err(busy(&std::fs::read_to_string(lock).unwrap_or_default()))
                }
                Err(e) => Err(Error::io(lock, e)),
            }
        }
        // Alive, elsewhere, or unreadable (being written this instant): in use.
        false => Err(busy(if text.is_empty() {
            "a run whose lock file is empty or unreadable"
        } else {
            &text
        })),
    }
}
