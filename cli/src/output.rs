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

/// One subcase's displacement list as JSON text.
fn disp_text(u: &Displacements) -> String {
    use std::fmt::Write as _;
    // About 140 characters a node.
    let mut s = String::with_capacity(2 + 140 * u.nodes().len());
    s.push('[');
    // The values are 6 per node in node order: read them in place rather than looking each
    // node up again.
    for (k, (n, v)) in u.nodes().iter().zip(u.values.chunks_exact(6)).enumerate() {
        let sep = if k > 0 { "," } else { "" };
        // Writing to a String cannot fail.
        let _ = write!(
            s,
            "{sep}\n    {{\"grid\": {}, \"t\": [{:e}, {:e}, {:e}], \"r\": [{:e}, {:e}, {:e}]}}",
            n.0, v[0], v[1], v[2], v[3], v[4], v[5]
        );
    }
    s.push(']');
    s
}

/// Stream the static results as
/// `{"subcases": [{"id", "displacements": [{"grid", "t", "r"}]}]}` without building them
/// all in memory (100 subcases of a 100,000-DOF model are half a gigabyte of text): the
/// subcases are formatted a few at a time, one per thread, and written in order (the text is
/// the same whatever the number of threads).
pub fn write_static_json(w: &mut dyn Write, results: &[(u32, Displacements)]) -> Result<()> {
    let t0 = std::time::Instant::now();
    write_static_json_inner(w, results)?;
    if std::env::var_os("WINGDIV_TIMING").is_some() {
        eprintln!("timing: output: static JSON: {:.3} s", t0.elapsed().as_secs_f64());
    }
    Ok(())
}

fn write_static_json_inner(w: &mut dyn Write, results: &[(u32, Displacements)]) -> Result<()> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 8);
    w.write_all(b"{\"subcases\": [")?;
    let mut k = 0usize;
    for batch in results.chunks(threads) {
        let texts: Vec<String> = std::thread::scope(|sc| {
            // A subcase whose thread cannot be started is formatted here instead.
            let handles: Vec<_> = batch
                .iter()
                .skip(1)
                .map(|(_, u)| std::thread::Builder::new().spawn_scoped(sc, move || disp_text(u)).ok())
                .collect();
            let mut texts = vec![disp_text(&batch[0].1)];
            for (h, (_, u)) in handles.into_iter().zip(&batch[1..]) {
                texts.push(match h {
                    Some(h) => h
                        .join()
                        .map_err(|_| anyhow::anyhow!("formatting the displacements failed"))?,
                    None => disp_text(u),
                });
            }
            Ok::<_, anyhow::Error>(texts)
        })?;
        for ((id, _), text) in batch.iter().zip(texts) {
            let sep = if k > 0 { "," } else { "" };
            write!(w, "{sep}\n  {{\"id\": {id}, \"displacements\": ")?;
            w.write_all(text.as_bytes())?;
            w.write_all(b"}")?;
            k += 1;
        }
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
