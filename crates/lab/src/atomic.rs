//! Writing outputs so that a reader never sees half of one, no user's file is ever clobbered
//! by a temporary file, and a failed or interrupted command leaves nothing behind.
//!
//! - Every output is written to a temporary file beside its target, created exclusively
//!   (`O_EXCL`) under a name no user file has (`.<name>.cordon-<pid>-<nonce>.tmp`), fully
//!   written and synced, then renamed over the target.
//! - Inside a [`Batch`] (one per command), the renames wait until [`Batch::commit`]: a
//!   command whose run fails leaves none of its outputs, and earlier files stay as they were.
//! - A path that names a symlink is written through: the link's final target is replaced,
//!   the link stays. A path that names a device or a FIFO (`/dev/null`) is written to
//!   directly (an [`OutputFile`] as it goes, [`write_atomic`]'s bytes when the batch
//!   commits); nothing is renamed over it. A folder, a dangling link or a missing parent
//!   folder is refused by [`check_output`] before anything runs.
//! - Every temporary file and staging folder is registered while it exists, so a signal
//!   handler can remove them ([`remove_live_outputs`]); and [`remove_stale`] removes the ones
//!   a killed process (a dead PID) left behind, as each later run writes beside them.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// An I/O failure of an output: the file it was working on, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct AtomicWriteError {
    /// The temporary file or the destination.
    pub path: PathBuf,
    /// The I/O error.
    pub source: std::io::Error,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> AtomicWriteError + '_ {
    move |source| AtomicWriteError {
        path: path.to_path_buf(),
        source,
    }
}

/// What an output path names, once checked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// A regular file (or none yet): written beside and renamed over. The path is the
    /// symlink's final target when the user named a link.
    File(PathBuf),
    /// A device, FIFO or other non-regular file: written to directly.
    Device(PathBuf),
}

/// Temporary files and staging folders that exist now: what a signal handler removes.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The command's batch, when one is open: outputs waiting for [`Batch::commit`].
static BATCH: Mutex<Option<Vec<Pending>>> = Mutex::new(None);

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

fn register(path: &Path) {
    lock(&LIVE).push(path.to_path_buf());
}

fn unregister(path: &Path) {
    let mut live = lock(&LIVE);
    if let Some(i) = live.iter().position(|p| p == path) {
        live.swap_remove(i);
    }
}

/// Removes every registered temporary file and staging folder of this process. For a signal
/// handler (`cordon` calls it on SIGINT, SIGTERM and SIGHUP, from a thread of its own); the
/// registry stays locked afterwards, so no commit can start once it has run.
pub fn remove_live_outputs() {
    let mut live = lock(&LIVE);
    for p in live.drain(..) {
        if p.is_dir() {
            // A worker may be creating a file in it at this moment: try again then.
            for _ in 0..3 {
                if fs::remove_dir_all(&p).is_ok() || !p.exists() {
                    break;
                }
            }
        } else {
            let _ = fs::remove_file(&p);
        }
    }
    // Hold the lock for good: the process is about to exit.
    std::mem::forget(live);
}

/// The marker in the names of this module's temporary files and staging folders.
const MARK: &str = ".cordon-";

/// A name for a new temporary beside `target`: `.<name>.cordon-<pid>-<nonce>.<ext>`.
fn temp_name(target: &Path, ext: &str) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = parent_of(target);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_owned());
    // Keep the whole name within common limits (255 bytes).
    let name: String = name.chars().take(120).collect();
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let nonce = COUNTER.fetch_add(1, Ordering::Relaxed) ^ (u64::from(nanos) << 20);
    dir.join(format!(
        ".{name}{MARK}{}-{nonce:x}.{ext}",
        std::process::id()
    ))
}

/// The folder `path` is in (`.` for a bare file name).
pub fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Creates a new temporary file beside `target`, exclusively (it cannot be an existing file),
/// and registers it.
fn create_temp(target: &Path) -> Result<(fs::File, PathBuf), AtomicWriteError> {
    remove_stale(&parent_of(target));
    let mut last = None;
    for _ in 0..16 {
        let tmp = temp_name(target, "tmp");
        match fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => {
                register(&tmp);
                return Ok((f, tmp));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(io_err(&tmp)(e)),
        }
    }
    Err(io_err(target)(last.unwrap_or_else(|| {
        std::io::Error::other("no free temporary file name")
    })))
}

/// Creates a new staging folder `.<stem>.cordon-<pid>-<nonce>.staging` in `dir` (which must
/// exist) and registers it; [`release_staging`] unregisters it once it is gone or moved.
pub fn create_staging(dir: &Path, stem: &str) -> Result<PathBuf, AtomicWriteError> {
    remove_stale(dir);
    let mut last = None;
    for _ in 0..16 {
        let path = temp_name(&dir.join(stem), "staging");
        match fs::create_dir(&path) {
            Ok(()) => {
                register(&path);
                return Ok(path);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(io_err(&path)(e)),
        }
    }
    Err(io_err(dir)(last.unwrap_or_else(|| {
        std::io::Error::other("no free staging folder name")
    })))
}

/// Removes the staging folder `path` (if it is still there) and unregisters it.
pub fn release_staging(path: &Path) {
    let _ = fs::remove_dir_all(path);
    unregister(path);
}

/// Whether process `pid` exists (a process we may not signal exists too).
#[cfg(unix)]
fn alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return true;
    };
    // SAFETY: signal 0 checks that the process exists and sends nothing.
    let r = unsafe { libc::kill(pid, 0) };
    r == 0 || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

#[cfg(not(unix))]
fn alive(_pid: u32) -> bool {
    true
}

/// The PID in the name of one of this module's temporaries (`.x.cordon-<pid>-<nonce>.tmp`,
/// `….staging`), or of an older demo staging folder (`.<name>.<pid>.staging`).
fn owner_pid(name: &str) -> Option<u32> {
    if !name.starts_with('.') {
        return None;
    }
    if let Some(i) = name.rfind(MARK) {
        let rest = &name[i + MARK.len()..];
        let (pid, rest) = rest.split_once('-')?;
        let (nonce, ext) = rest.split_once('.')?;
        if (ext == "tmp" || ext == "staging")
            && !nonce.is_empty()
            && nonce.chars().all(|c| c.is_ascii_hexdigit())
        {
            return pid.parse().ok();
        }
        return None;
    }
    let stem = name.strip_suffix(".staging")?;
    let (_, pid) = stem.rsplit_once('.')?;
    pid.parse().ok()
}

/// Removes from `dir` the temporary files and staging folders that a process which no longer
/// exists left there (killed, say, with SIGKILL). Best effort: errors are ignored.
pub fn remove_stale(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let me = std::process::id();
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = owner_pid(&name.to_string_lossy()) else {
            continue;
        };
        if pid == me || alive(pid) {
            continue;
        }
        let p = e.path();
        match e.file_type() {
            Ok(t) if t.is_dir() => {
                let _ = fs::remove_dir_all(&p);
            }
            Ok(_) => {
                let _ = fs::remove_file(&p);
            }
            Err(_) => {}
        }
    }
}

/// Checks an output path before a command runs: what it names, and that it can be written.
/// Refused (with the reason): an empty path, a folder, a dangling symlink, a missing parent
/// folder, a parent folder this process cannot create files in.
pub fn check_output(path: &Path) -> Result<Target, String> {
    if path.as_os_str().is_empty() {
        return Err("is empty: give a file name".into());
    }
    if path.file_name().is_none() || path.to_string_lossy().ends_with('/') {
        return Err(format!("{} is not a file name", path.display()));
    }
    match fs::symlink_metadata(path) {
        Ok(md) => {
            let resolved = if md.file_type().is_symlink() {
                fs::canonicalize(path).map_err(|e| {
                    format!("{} is a symlink to nothing usable: {e}", path.display())
                })?
            } else {
                path.to_path_buf()
            };
            let md = fs::metadata(&resolved)
                .map_err(|e| format!("cannot inspect {}: {e}", resolved.display()))?;
            if md.is_dir() {
                Err(format!("{} is a folder, not a file", path.display()))
            } else if md.is_file() {
                probe(&parent_of(&resolved))?;
                Ok(Target::File(resolved))
            } else {
                Ok(Target::Device(resolved))
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let dir = parent_of(path);
            match fs::metadata(&dir) {
                Ok(md) if md.is_dir() => {}
                Ok(_) => return Err(format!("{} is not a folder", dir.display())),
                Err(_) => return Err(format!("the folder {} does not exist", dir.display())),
            }
            probe(&dir)?;
            Ok(Target::File(path.to_path_buf()))
        }
        Err(e) => Err(format!("cannot inspect {}: {e}", path.display())),
    }
}

/// Checks that files can be created in `dir` by creating and removing one.
fn probe(dir: &Path) -> Result<(), String> {
    let (f, tmp) = create_temp(&dir.join("probe"))
        .map_err(|e| format!("cannot create files in {}: {}", dir.display(), e.source))?;
    drop(f);
    let _ = fs::remove_file(&tmp);
    unregister(&tmp);
    Ok(())
}

/// An output waiting in the batch.
enum Pending {
    /// A written temporary file and the file it replaces.
    Rename { tmp: PathBuf, target: PathBuf },
    /// The bytes for a device.
    Device { target: PathBuf, bytes: Vec<u8> },
}

impl Pending {
    fn discard(self) {
        if let Pending::Rename { tmp, .. } = self {
            let _ = fs::remove_file(&tmp);
            unregister(&tmp);
        }
    }
}

/// Queues `p` in the open batch, or returns it when none is open.
fn enqueue(p: Pending) -> Option<Pending> {
    let mut batch = lock(&BATCH);
    match batch.as_mut() {
        Some(v) => {
            v.push(p);
            None
        }
        None => Some(p),
    }
}

fn complete(p: Pending) -> Result<(), AtomicWriteError> {
    match p {
        Pending::Rename { tmp, target } => {
            let r = fs::rename(&tmp, &target).map_err(io_err(&target));
            if r.is_err() {
                let _ = fs::remove_file(&tmp);
            }
            unregister(&tmp);
            r
        }
        Pending::Device { target, bytes } => {
            let mut f = fs::OpenOptions::new()
                .write(true)
                .open(&target)
                .map_err(io_err(&target))?;
            f.write_all(&bytes).map_err(io_err(&target))?;
            f.flush().map_err(io_err(&target))
        }
    }
}

/// The outputs of one command: while a batch is open, every output ([`write_atomic`],
/// [`OutputFile`]) is written to its temporary file and waits; [`Batch::commit`] renames them
/// all into place, and dropping the batch uncommitted removes them. One batch at a time.
#[must_use = "a batch that is dropped discards its outputs"]
pub struct Batch {
    _open: (),
}

impl Batch {
    /// Opens the process's batch (an already open one is discarded first).
    pub fn begin() -> Self {
        let old = lock(&BATCH).replace(Vec::new());
        old.into_iter().flatten().for_each(Pending::discard);
        Self { _open: () }
    }

    /// Renames every waiting output into place (and writes the devices' bytes), in the order
    /// they were written. On an error the outputs not yet in place are removed.
    pub fn commit(self) -> Result<(), AtomicWriteError> {
        let pending = lock(&BATCH).take().unwrap_or_default();
        let mut devices = Vec::new();
        let mut result = Ok(());
        {
            // The renames run under the registry's lock, so a signal's cleanup waits for
            // them: a command's files arrive all or none.
            let mut live = lock(&LIVE);
            for p in pending {
                match p {
                    Pending::Rename { tmp, target } => {
                        if result.is_ok() {
                            result = fs::rename(&tmp, &target).map_err(io_err(&target));
                        }
                        if result.is_err() {
                            let _ = fs::remove_file(&tmp);
                        }
                        live.retain(|x| *x != tmp);
                    }
                    d @ Pending::Device { .. } => devices.push(d),
                }
            }
        }
        for d in devices {
            if result.is_ok() {
                result = complete(d);
            }
        }
        result
    }
}

impl Drop for Batch {
    fn drop(&mut self) {
        let pending = lock(&BATCH).take();
        pending.into_iter().flatten().for_each(Pending::discard);
    }
}

/// Writes `bytes` to `path` ([`check_output`]'s rules): to a temporary file next to the file
/// `path` names, renamed over it now, or when the open [`Batch`] commits; a device gets the
/// bytes directly. On error nothing is left and `path` is untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AtomicWriteError> {
    if let Ok(Target::Device(target)) = check_output(path) {
        let p = Pending::Device {
            target,
            bytes: bytes.to_vec(),
        };
        return match enqueue(p) {
            None => Ok(()),
            Some(p) => complete(p),
        };
    }
    let mut f = OutputFile::create(path)?;
    f.write_all(bytes).map_err(io_err(path))?;
    f.finish()
}

/// An output written as it goes (a trace): to a temporary file next to its target, renamed
/// over it by [`OutputFile::finish`] (or when the open [`Batch`] commits); removed if dropped
/// unfinished. A device target is written to directly, as it goes, even in a batch.
pub struct OutputFile {
    writer: Option<BufWriter<fs::File>>,
    /// The temporary file, for a regular target.
    tmp: Option<PathBuf>,
    target: PathBuf,
}

impl OutputFile {
    /// Starts the output `path` ([`check_output`]'s rules; a refusal is an error of kind
    /// `InvalidInput`).
    pub fn create(path: &Path) -> Result<Self, AtomicWriteError> {
        let target = check_output(path).map_err(|reason| AtomicWriteError {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidInput, reason),
        })?;
        match target {
            Target::File(target) => {
                let (f, tmp) = create_temp(&target)?;
                Ok(Self {
                    writer: Some(BufWriter::new(f)),
                    tmp: Some(tmp),
                    target,
                })
            }
            // Streamed as it goes, batch or not: a device has no "none" to keep, and a trace
            // to /dev/null should not be held in memory.
            Target::Device(target) => {
                let f = fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(io_err(&target))?;
                Ok(Self {
                    writer: Some(BufWriter::new(f)),
                    tmp: None,
                    target,
                })
            }
        }
    }

    /// The file the output ends up in (a symlink's target), m.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flushes and syncs the output and puts it in place (or queues it in the open batch).
    /// Every I/O error, the last write's included, is returned.
    pub fn finish(mut self) -> Result<(), AtomicWriteError> {
        let at = self.tmp.clone().unwrap_or_else(|| self.target.clone());
        let w = self
            .writer
            .take()
            .expect("an unfinished output has a writer");
        let f = w.into_inner().map_err(|e| io_err(&at)(e.into_error()))?;
        match self.tmp.take() {
            Some(tmp) => {
                let synced = f.sync_all().map_err(io_err(&tmp));
                drop(f);
                if let Err(e) = synced {
                    let _ = fs::remove_file(&tmp);
                    unregister(&tmp);
                    return Err(e);
                }
                let p = Pending::Rename {
                    tmp,
                    target: self.target.clone(),
                };
                match enqueue(p) {
                    None => Ok(()),
                    Some(p) => complete(p),
                }
            }
            // A device: flushed; syncing a character device means nothing.
            None => Ok(()),
        }
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.writer {
            Some(w) => w.write(buf),
            None => Err(std::io::Error::other("the output is finished")),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.writer {
            Some(w) => w.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if let Some(tmp) = self.tmp.take() {
            // Unfinished: the target stays as it was.
            drop(self.writer.take());
            let _ = fs::remove_file(&tmp);
            unregister(&tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn owner_pids_are_read_only_from_our_own_names() {
        assert_eq!(owner_pid(".t.jsonl.cordon-123-af.tmp"), Some(123));
        assert_eq!(owner_pid(".demo.cordon-77-1f0.staging"), Some(77));
        assert_eq!(owner_pid(".demo.4242.staging"), Some(4242));
        assert_eq!(owner_pid("t.jsonl.cordon-123-af.tmp"), None);
        assert_eq!(owner_pid(".t.jsonl.cordon-123-xyz.tmp"), None);
        assert_eq!(owner_pid(".t.cordon-123-af.partial"), None);
        assert_eq!(owner_pid("results.partial"), None);
        assert_eq!(owner_pid(".results.partial"), None);
    }
}
