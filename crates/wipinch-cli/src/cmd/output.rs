//! A command's output files: all of them planned and checked before any work
//! ([`OutputPlan`]), claimed against other writers (a lock beside each), and written whole or
//! not at all under a temporary name unique to the writer ([`Pending`], [`write_atomically`]).
//!
//! The lock of `DIR/NAME` is `DIR/.NAME.wipinch-lock`, held (`flock`) from the plan's check
//! (or the start of the write) until the process ends, and removed by its holder; a second
//! process that finds it held is refused before it does any work. The temporary file is
//! `DIR/.NAME.<pid>-<n>.part`, created exclusively, synced and renamed over `NAME`: no two
//! writers share one, and a kill leaves no truncated file under the name. An output that names a
//! symbolic link is written to the link's target (the link stays); one that names a device or a
//! pipe (`/dev/stdout`) is written straight into it.

use crate::bad_input;
use anyhow::{Context, Result};
use std::fs::File;
use std::io::Write;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// One file's identity: the device and inode of an existing file, else the path it will have
/// (its nearest existing folder resolved, the rest of the path appended).
#[derive(Debug, Clone, PartialEq, Eq)]
enum Identity {
    Node(u64, u64),
    Path(PathBuf),
}

fn identity(path: &Path) -> Identity {
    if let Ok(m) = std::fs::metadata(path) {
        return Identity::Node(m.dev(), m.ino());
    }
    let mut rest = Vec::new();
    let mut at = path;
    loop {
        let base = if at.as_os_str().is_empty() { Path::new(".") } else { at };
        if let Ok(real) = base.canonicalize() {
            let mut p = real;
            p.extend(rest.iter().rev());
            return Identity::Path(p);
        }
        match (at.parent(), at.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_owned());
                at = parent;
            }
            _ => return Identity::Path(path.to_owned()),
        }
    }
}

/// Refuses a path holding a character a terminal would act on (ESC, CR, a bidirectional
/// override): every path a command reads or writes may be printed.
pub(crate) fn printable_path(flag: &str, path: &Path) -> Result<()> {
    match wipinch_mech::unprintable(&path.to_string_lossy()) {
        // The message is escaped by `main`.
        Some(c) => Err(bad_input(format!(
            "{flag} {}: the path holds the character {c:?}; give a path of printable characters",
            path.display()
        ))),
        None => Ok(()),
    }
}

/// Where the bytes of an output go.
#[derive(Debug)]
enum Target {
    /// A regular file (existing or not) at this path, with symbolic links resolved.
    Regular(PathBuf),
    /// A device or a pipe: written straight into, not replaced.
    Special,
}

/// The kind of a non-regular file, in words.
pub(crate) fn kind_of(ft: std::fs::FileType) -> &'static str {
    if ft.is_dir() {
        "a folder"
    } else if ft.is_fifo() {
        "a named pipe"
    } else if ft.is_socket() {
        "a socket"
    } else if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else {
        "not a regular file"
    }
}

/// Resolves an output file's path, refusing what cannot be one: a folder, a missing folder, a
/// dangling symbolic link.
fn target(flag: &str, path: &Path) -> Result<Target> {
    let shown = path.display();
    if path.as_os_str().is_empty() {
        return Err(bad_input(format!("{flag} '': an empty path; give a file path")));
    }
    printable_path(flag, path)?;
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => {
            return Err(bad_input(format!("{flag} {shown}: is a folder; give a file path")));
        }
        Ok(m) if m.is_file() => {
            let real = path.canonicalize().with_context(|| format!("{flag} {shown}"))?;
            return Ok(Target::Regular(real));
        }
        Ok(m) if m.file_type().is_block_device() || m.file_type().is_socket() => {
            return Err(bad_input(format!(
                "{flag} {shown}: is {}; give a file path, a terminal or a pipe",
                kind_of(m.file_type())
            )));
        }
        Ok(_) => return Ok(Target::Special),
        Err(_) => {}
    }
    if std::fs::symlink_metadata(path).is_ok() {
        return Err(bad_input(format!(
            "{flag} {shown}: a symbolic link to a missing file; give a file path"
        )));
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(bad_input(format!(
            "{flag} {shown}: the folder {} does not exist",
            parent.display()
        )));
    }
    let name = path.file_name().ok_or_else(|| {
        bad_input(format!("{flag} {shown}: names no file (it ends in '..'); give a file path"))
    })?;
    let dir = parent.canonicalize().with_context(|| format!("{flag} {shown}"))?;
    Ok(Target::Regular(dir.join(name)))
}

/// Opens a device or pipe output for writing without blocking: a named pipe with no reader
/// would block `open` forever, and fails at once instead (ENXIO). Once it has a reader, the
/// output is opened again for blocking writes.
fn probe_special(flag: &str, path: &Path) -> Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new().write(true).custom_flags(libc::O_NONBLOCK).open(path).map_err(|e| {
        let why = if e.raw_os_error() == Some(libc::ENXIO) {
            "a named pipe that no process reads; start its reader first".to_string()
        } else {
            format!("cannot open: {e}")
        };
        bad_input(format!("{flag} {}: {why}", path.display()))
    })
}

/// A hidden file beside `path`: `DIR/.NAME<suffix>`.
fn beside(path: &Path, suffix: &str) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(path.file_name().unwrap_or_default());
    name.push(suffix);
    path.with_file_name(name)
}

/// A held lock on one output.
#[derive(Debug)]
struct Claim {
    /// The output's resolved path.
    path: PathBuf,
    lock_path: PathBuf,
    _lock: File,
}

impl Drop for Claim {
    fn drop(&mut self) {
        // Removed while held: a process waiting on the old file finds it gone and retries.
        let _ = std::fs::remove_file(&self.lock_path);
    }
}

/// The claims this process holds, released when it ends ([`release_all`]).
static CLAIMS: Mutex<Vec<Claim>> = Mutex::new(Vec::new());

/// Takes the lock of the regular file `path` (resolved) for this process, unless it holds it.
fn claim(flag: &str, shown: &Path, path: &Path) -> Result<()> {
    let mut claims = CLAIMS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if claims.iter().any(|c| c.path == path) {
        return Ok(());
    }
    let lock_path = beside(path, ".wipinch-lock");
    let cannot = |e: std::io::Error| {
        anyhow::Error::new(e).context(format!(
            "{flag} {}: cannot lock {}",
            shown.display(),
            lock_path.display()
        ))
    };
    // The holder removes its lock file when done: a lock taken on a removed file is retried.
    for _ in 0..100 {
        let lock = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&lock_path)
            .map_err(cannot)?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(bad_input(format!(
                    "{flag} {}: another process is writing it (it holds {}); wait for it to end \
                     or choose another path",
                    shown.display(),
                    lock_path.display()
                )));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(cannot(e)),
        }
        let held = lock.metadata().map_err(cannot)?;
        let still_there = std::fs::metadata(&lock_path)
            .is_ok_and(|m| m.ino() == held.ino() && m.dev() == held.dev());
        if still_there {
            claims.push(Claim { path: path.to_owned(), lock_path, _lock: lock });
            return Ok(());
        }
    }
    Err(bad_input(format!(
        "{flag} {}: its lock {} keeps being replaced by other processes; choose another path",
        shown.display(),
        lock_path.display()
    )))
}

/// Releases every output this process claimed (removing the lock files). `main` calls it when
/// the command ends, whether it succeeded or not.
pub(crate) fn release_all() {
    CLAIMS.lock().unwrap_or_else(std::sync::PoisonError::into_inner).clear();
}

/// An output file being written: finish it with [`Pending::commit`]; dropped uncommitted, its
/// temporary file is removed and the name keeps what it held.
#[derive(Debug)]
pub(crate) struct Pending {
    what: String,
    shown: PathBuf,
    /// The temporary file and the final path of a regular output; `None` for a device or pipe.
    rename: Option<(PathBuf, PathBuf)>,
    committed: bool,
}

/// How many temporary files this process has made (part of each one's name).
static SERIAL: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

impl Pending {
    /// Opens the output `path` of `what` (the flag) for writing: claims it and creates its
    /// unique temporary file (or opens the device or pipe it names).
    pub(crate) fn create(what: &str, path: &Path) -> Result<(File, Self)> {
        let shown = path.display();
        match target(what, path)? {
            Target::Special => {
                let probe = probe_special(what, path)?;
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(path)
                    .with_context(|| format!("{what} {shown}: cannot open"))?;
                drop(probe);
                let p = Pending {
                    what: what.into(),
                    shown: path.into(),
                    rename: None,
                    committed: false,
                };
                Ok((file, p))
            }
            Target::Regular(real) => {
                claim(what, path, &real)?;
                let n = SERIAL.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let part = beside(&real, &format!(".{}-{n}.part", std::process::id()));
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .open(&part)
                    .with_context(|| format!("{what} {shown}: cannot create {}", part.display()))?;
                let p = Pending {
                    what: what.into(),
                    shown: path.into(),
                    rename: Some((part, real)),
                    committed: false,
                };
                Ok((file, p))
            }
        }
    }

    /// Completes the output: `file` (the one [`Pending::create`] gave, all written) is synced
    /// and renamed over the name.
    pub(crate) fn commit(mut self, file: File) -> Result<()> {
        let cannot = || format!("{} {}: cannot write", self.what, self.shown.display());
        match &self.rename {
            Some((part, real)) => {
                file.sync_all().with_context(cannot)?;
                drop(file);
                std::fs::rename(part, real).with_context(cannot)?;
            }
            None => drop(file),
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if let (false, Some((part, _))) = (self.committed, &self.rename) {
            let _ = std::fs::remove_file(part);
        }
    }
}

/// Writes an output file whole or not at all (see the module doc).
pub(crate) fn write_atomically(what: &str, path: &Path, bytes: &[u8]) -> Result<()> {
    let (mut file, pending) = Pending::create(what, path)?;
    file.write_all(bytes).with_context(|| format!("{what} {}: cannot write", path.display()))?;
    pending.commit(file)
}

/// One planned output.
#[derive(Debug)]
struct Planned {
    flag: String,
    path: PathBuf,
    folder: bool,
}

/// Every output of one command, checked together before any work: each file's folder exists
/// (a folder output is created), no file output is a folder and no folder output a file, no
/// output is an input or another output (folders may be shared), and no other process is
/// writing one of them.
#[derive(Debug, Default)]
pub(crate) struct OutputPlan {
    inputs: Vec<PathBuf>,
    outputs: Vec<Planned>,
}

impl OutputPlan {
    /// A plan of a command that reads `inputs`.
    pub(crate) fn new<'a>(inputs: impl IntoIterator<Item = Option<&'a Path>>) -> Self {
        let inputs = inputs.into_iter().flatten().map(Path::to_owned).collect();
        OutputPlan { inputs, outputs: Vec::new() }
    }

    /// Adds the output file of `flag`, if given.
    pub(crate) fn file(mut self, flag: &str, path: Option<&Path>) -> Self {
        if let Some(path) = path {
            self.outputs.push(Planned { flag: flag.into(), path: path.into(), folder: false });
        }
        self
    }

    /// Adds the output folder of `flag` and the files the command writes into it.
    pub(crate) fn folder<'n>(
        mut self,
        flag: &str,
        dir: &Path,
        files: impl IntoIterator<Item = &'n str>,
    ) -> Self {
        self.outputs.push(Planned { flag: flag.into(), path: dir.into(), folder: true });
        for name in files {
            self.outputs.push(Planned { flag: flag.into(), path: dir.join(name), folder: false });
        }
        self
    }

    /// Checks the plan and claims its files (see [`OutputPlan`]).
    pub(crate) fn check(self) -> Result<()> {
        let inputs: Vec<(Identity, &Path)> =
            self.inputs.iter().map(|p| (identity(p), p.as_path())).collect();
        let mut seen: Vec<(Identity, &Planned)> = Vec::new();
        for o in &self.outputs {
            let shown = o.path.display();
            let meta = std::fs::metadata(&o.path);
            // A file in a planned folder that does not exist yet is checked when written.
            let in_new_folder = meta.is_err()
                && self.outputs.iter().any(|f| f.folder && o.path.parent() == Some(&f.path))
                && o.path.parent().is_some_and(|d| !d.exists());
            match &meta {
                Ok(m) if o.folder && !m.is_dir() => {
                    return Err(bad_input(format!(
                        "{} {shown}: is {}, not a folder; give a folder (created if missing)",
                        o.flag,
                        if m.is_file() { "a file" } else { kind_of(m.file_type()) }
                    )));
                }
                _ if o.folder || in_new_folder => {}
                _ => {
                    target(&o.flag, &o.path)?;
                }
            }
            let id = identity(&o.path);
            if let Some((_, input)) = inputs.iter().find(|(i, _)| *i == id) {
                return Err(bad_input(format!(
                    "{} {shown}: is also an input ({}); choose another output path",
                    o.flag,
                    input.display()
                )));
            }
            // Two outputs may share a folder (`view --svg figs --png figs`), not a file.
            if let Some((_, other)) = seen.iter().find(|(i, p)| *i == id && !(o.folder && p.folder))
            {
                let what = if other.flag == o.flag {
                    format!("is written twice by {}", o.flag)
                } else {
                    format!("is also the output of {} ({})", other.flag, other.path.display())
                };
                return Err(bad_input(format!(
                    "{} {shown}: {what}; give each output its own path",
                    o.flag
                )));
            }
            seen.push((id, o));
        }
        for o in self.outputs.iter().filter(|o| !o.folder) {
            match target(&o.flag, &o.path) {
                Ok(Target::Regular(real)) => claim(&o.flag, &o.path, &real)?,
                Ok(Target::Special) => drop(probe_special(&o.flag, &o.path)?),
                Err(_) => {}
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// Issue 40: every writer shared one `<out>.part`. Two writers now have two temporary
    /// files; one abandoned leaves the name as it was, one committed replaces it whole.
    #[test]
    fn each_writer_has_its_own_temporary_file_and_an_abandoned_one_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("x.txt");
        std::fs::write(&out, b"before").unwrap();
        let (mut first, abandoned) = Pending::create("--a", &out).unwrap();
        let (mut second, pending) = Pending::create("--b", &out).unwrap();
        let parts = names(dir.path()).into_iter().filter(|n| n.ends_with(".part")).count();
        assert_eq!(parts, 2);
        first.write_all(b"one").unwrap();
        drop((first, abandoned));
        assert_eq!(std::fs::read(&out).unwrap(), b"before");
        second.write_all(b"two").unwrap();
        pending.commit(second).unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"two");
        assert_eq!(names(dir.path()), [".x.txt.wipinch-lock", "x.txt"]);
        release_all();
        assert_eq!(names(dir.path()), ["x.txt"]);
    }

    /// The plan knows a file by what it is: an output given through a link or a second
    /// spelling of its path collides with the first.
    #[test]
    fn outputs_collide_by_identity_not_by_spelling() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir(d.join("sub")).unwrap();
        let a = d.join("a.json");
        let other = d.join("sub").join("..").join("a.json");
        let e = OutputPlan::new([]).file("--out", Some(&a)).file("--view", Some(&other)).check();
        let e = e.unwrap_err().to_string();
        assert!(e.contains("--view") && e.contains("is also the output of --out"), "{e}");
        std::fs::write(&a, b"x").unwrap();
        std::os::unix::fs::symlink(&a, d.join("link.json")).unwrap();
        let e = OutputPlan::new([Some(a.as_path())])
            .file("--out", Some(&d.join("link.json")))
            .check()
            .unwrap_err()
            .to_string();
        assert!(e.contains("is also an input"), "{e}");
    }
}
