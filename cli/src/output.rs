//! Printing and JSON output of results.

use anyhow::{Context, Result};
use serde_json::{Value, json};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use wingdiv_core::bulk::LoadedDeck;
use wingdiv_core::{Displacements, Dof};
use wingdiv_core::{DofRef, Field, MassKind, Modes, Structure};

/// Write a file atomically: to a temporary file beside it, then rename.
pub fn write_atomic(path: &Path, text: &str) -> Result<()> {
    write_atomic_with(path, |w| Ok(w.write_all(text.as_bytes())?))
}

/// Write a file atomically through a buffered writer: to a temporary file beside it, then
/// rename. On any error the temporary file is removed and the target is left untouched.
pub fn write_atomic_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let name = path
        .file_name()
        .context("output path has no file name")?
        .to_string_lossy();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| -> Result<()> {
        let f = std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let mut w = BufWriter::new(f);
        fill(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all()?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e.context(format!("writing {}", path.display())));
    }
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

fn write_disp(w: &mut dyn Write, u: &Displacements) -> Result<()> {
    w.write_all(b"[")?;
    for (k, n) in u.nodes().iter().enumerate() {
        let (t, r) = (u.translation(*n), u.rotation(*n));
        let sep = if k > 0 { "," } else { "" };
        write!(
            w,
            "{sep}\n    {{\"grid\": {}, \"t\": [{:e}, {:e}, {:e}], \"r\": [{:e}, {:e}, {:e}]}}",
            n.0, t[0], t[1], t[2], r[0], r[1], r[2]
        )?;
    }
    w.write_all(b"]")?;
    Ok(())
}

/// Stream the static results as
/// `{"subcases": [{"id", "displacements": [{"grid", "t", "r"}]}]}` without building them
/// in memory (100 subcases of a 100,000-DOF model are half a gigabyte of text).
pub fn write_static_json(w: &mut dyn Write, results: &[(u32, Displacements)]) -> Result<()> {
    w.write_all(b"{\"subcases\": [")?;
    for (k, (id, u)) in results.iter().enumerate() {
        let sep = if k > 0 { "," } else { "" };
        write!(w, "{sep}\n  {{\"id\": {id}, \"displacements\": ")?;
        write_disp(w, u)?;
        w.write_all(b"}")?;
    }
    w.write_all(b"\n]}\n")?;
    Ok(())
}

/// Up to `n` DOFs as a short list.
pub fn dof_list(d: &[DofRef], n: usize) -> String {
    if d.is_empty() {
        return String::new();
    }
    let mut s: Vec<String> = d.iter().take(n).map(|d| d.to_string()).collect();
    if d.len() > n {
        s.push(format!("... and {} more", d.len() - n));
    }
    format!(": {}", s.join(", "))
}

fn disp_json(u: &Displacements) -> Vec<Value> {
    u.nodes()
        .iter()
        .map(|n| json!({"grid": n.0, "t": u.translation(*n), "r": u.rotation(*n)}))
        .collect()
}

/// `{"modes": [{"mode", "frequency_hz", "eigenvalue", "residual", "converged", "shape"}]}`
/// (`converged`: the residual passes `wingdiv_core::modes::RESIDUAL_LIMIT`).
pub fn modes_json(m: &Modes) -> Value {
    json!({"modes": (0..m.frequencies_hz.len()).map(|i| json!({
        "mode": i + 1,
        "frequency_hz": m.frequencies_hz[i],
        "eigenvalue": m.eigenvalues[i],
        "residual": m.residuals[i],
        "converged": m.converged.get(i).copied().unwrap_or(false),
        "shape": disp_json(&m.shapes[i]),
    })).collect::<Vec<_>>()})
}

/// Print displacements as a table.
pub fn print_displacements(u: &Displacements) {
    println!(
        "  {:>8} {:>13} {:>13} {:>13} {:>13} {:>13} {:>13}",
        "grid", "T1", "T2", "T3", "R1", "R2", "R3"
    );
    for n in u.nodes() {
        let v: Vec<String> = Dof::ALL.iter().map(|d| format!("{:>13.6e}", u.get(*n, *d))).collect();
        println!("  {:>8} {}", n.0, v.join(" "));
    }
}

/// Mass per direction and centre of gravity of every element's mass (rigid-body mass, as
/// Nastran's grid point weight generator); a direction's own coordinate is not defined by it.
pub fn print_mass(s: &Structure) {
    let (mass, cg) = s.mass_and_cg(MassKind::Lumped);
    if mass.iter().all(|m| *m == 0.0) {
        println!("total mass 0 (no RHO, NSM or concentrated mass)");
        return;
    }
    println!("mass (WTMASS applied) and centre of gravity (basic) by direction:");
    for (d, name) in ["x", "y", "z"].iter().enumerate() {
        match cg[d] {
            Some(c) => {
                let f = |v: f64| if v.is_nan() { "-".to_string() } else { format!("{v:.4}") };
                println!(
                    "  {name}: mass {:.6e}  cg ({}, {}, {})",
                    mass[d],
                    f(c[0]),
                    f(c[1]),
                    f(c[2])
                );
            }
            None => println!("  {name}: mass 0"),
        }
    }
}

/// The SUPORT DOFs of a deck (the reference DOFs of a free structure).
pub fn suport_dofs(l: &LoadedDeck) -> Result<Vec<DofRef>> {
    let aero = wingdiv_core::aerodata::AeroData::from_model(&l.model)?;
    Ok(aero
        .suports
        .iter()
        .flat_map(|s| s.points.iter())
        .flat_map(|(node, set)| set.iter().map(|dof| DofRef { node: *node, dof }))
        .collect())
}

/// The ND field of the EIGRL a METHOD selects.
pub fn eigrl_nd(l: &LoadedDeck, method: Option<u32>) -> Option<usize> {
    let m = method?;
    l.model
        .other
        .iter()
        .find(|c| c.name == "EIGRL" && c.id_hint() == Some(m as i64))
        .and_then(|c| match c.field(4) {
            Field::Int(n) if *n > 0 => Some(*n as usize),
            _ => None,
        })
}

/// The lock file of an output directory (see [`DirLock`]).
pub const LOCK_FILE: &str = ".wingdiv.lock";

/// An exclusive lock on an output directory, held while a study writes into it: the file
/// `DIR/.wingdiv.lock`, holding the owner's pid, with an exclusive advisory lock (`flock`) on
/// it. The operating system drops the advisory lock when the process ends in any way (also
/// `kill -9`), so a lock left by a dead process is stale by construction and is taken over;
/// the pid in the file only names the holder in the message. Released (file removed) on drop.
#[derive(Debug)]
pub struct DirLock {
    path: PathBuf,
    file: Option<std::fs::File>,
}

impl DirLock {
    /// Take the lock of `dir` (which must exist), or fail with a message naming the directory
    /// and the pid of the study holding it.
    pub fn acquire(dir: &Path) -> Result<DirLock> {
        #[cfg(unix)]
        use std::os::unix::fs::MetadataExt;
        let path = dir.join(LOCK_FILE);
        for _ in 0..20 {
            let file = std::fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path)
                .with_context(|| format!("creating the lock file {}", path.display()))?;
            match file.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    let holder = std::fs::read_to_string(&path).unwrap_or_default();
                    let holder = holder.trim();
                    let who = if holder.is_empty() {
                        "another wingdiv process".to_string()
                    } else {
                        format!("wingdiv process {holder}")
                    };
                    anyhow::bail!(
                        "{}: the output directory is in use by {who} (lock file {}); wait for that study to \
                         finish, or write this one elsewhere with --out DIR",
                        dir.display(),
                        path.display()
                    );
                }
                Err(std::fs::TryLockError::Error(e)) => {
                    return Err(e).with_context(|| format!("locking {}", path.display()));
                }
            }
            // The file may have been removed (released) by its previous holder between our open
            // and our lock: then we hold a lock on a deleted file; start again.
            #[cfg(unix)]
            let same = match (file.metadata(), std::fs::metadata(&path)) {
                (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
                _ => false,
            };
            #[cfg(not(unix))]
            let same = path.exists();
            if !same {
                continue;
            }
            let mut f = &file;
            f.set_len(0)
                .and_then(|()| writeln!(f, "{}", std::process::id()))
                .and_then(|()| f.sync_all())
                .with_context(|| format!("writing the lock file {}", path.display()))?;
            return Ok(DirLock { path, file: Some(file) });
        }
        anyhow::bail!(
            "{}: could not take the lock file (it keeps being replaced)",
            path.display()
        )
    }

    /// Remove the lock file and drop the lock.
    pub fn release(&mut self) {
        if let Some(file) = self.file.take() {
            let _ = std::fs::remove_file(&self.path);
            drop(file);
        }
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        self.release();
    }
}

/// Whether process `pid` runs (from `/proc`; where there is no `/proc`, every pid is taken
/// to run, so nothing is removed for it).
pub fn pid_alive(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    Path::new("/proc").join(pid.to_string()).exists()
}

/// The writer's pid in a temporary output's name: `.NAME.tmp-PID[.EXT]` (wingdiv_viz) or
/// `.NAME.tmpPID` ([`write_atomic_with`]); `None` for any other name.
pub fn temp_owner(name: &str) -> Option<u32> {
    if !name.starts_with('.') {
        return None;
    }
    let at = name.rfind(".tmp")?;
    let rest = &name[at + 4..];
    let rest = rest.strip_prefix('-').unwrap_or(rest);
    let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
    let tail = &rest[digits.len()..];
    if digits.is_empty() || !(tail.is_empty() || (tail.starts_with('.') && !tail[1..].contains('.'))) {
        return None;
    }
    digits.parse().ok()
}

/// The temporary outputs in `dir` left by processes that no longer run (a study killed
/// outright), sorted by name.
pub fn stale_temps(dir: &Path) -> Vec<PathBuf> {
    let own = std::process::id();
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
                .filter_map(|e| {
                    let name = e.file_name().to_string_lossy().into_owned();
                    let pid = temp_owner(&name)?;
                    (pid != own && !pid_alive(pid)).then(|| e.path())
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_give_their_writer() {
        assert_eq!(temp_owner(".study.tmp-123.mcap"), Some(123));
        assert_eq!(temp_owner(".results.tmp-7.csv"), Some(7));
        assert_eq!(temp_owner(".report.tmp-42"), Some(42));
        assert_eq!(temp_owner(".0001-x.bdf.tmp99"), Some(99));
        assert_eq!(temp_owner("results.csv"), None);
        assert_eq!(temp_owner(".wingdiv.lock"), None);
        assert_eq!(temp_owner(".x.tmp-12a"), None);
    }

    #[test]
    fn a_second_lock_on_a_directory_is_refused_and_release_frees_it() {
        let dir = std::env::temp_dir().join(format!("wingdiv-lock-unit-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        let first = DirLock::acquire(&dir);
        assert!(first.is_ok(), "{first:?}");
        let second = DirLock::acquire(&dir);
        let msg = second.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(
            msg.contains("in use by wingdiv process") && msg.contains(&std::process::id().to_string()),
            "{msg}"
        );
        drop(first);
        assert!(!dir.join(LOCK_FILE).exists());
        assert!(DirLock::acquire(&dir).is_ok());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
