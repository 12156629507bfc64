//! Many runs in parallel that an interrupt does not erase: the batch runner behind `qsls sweep`,
//! `qsls validate` and its realism study.
//!
//! - [`run`] flies jobs on rayon's pool, calls a progress callback as each ends, and starts no
//!   new job once a stop was asked for ([`request_stop`]; the CLI asks on SIGINT and SIGTERM,
//!   the signal a cluster sends before it preempts a job). The jobs already flying finish.
//! - A [`Journal`] keeps each finished job's result on disk the moment it ends: a JSON Lines
//!   file whose first line says what the batch is (its header) and each further line one
//!   result (`{"index": i, "result": ...}`), written, flushed and synced as the job ends. A batch
//!   opened again with `resume` reads it back, flies only the jobs not in it, and so ends with
//!   exactly the results of an uninterrupted batch (every job follows from its index alone).
//!   Without `resume` a journal left by an interrupted batch is refused, never overwritten.

use serde::Serialize;
use serde::de::DeserializeOwned;
use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set once a stop was asked for; read by [`run`] before each job.
static STOP: AtomicBool = AtomicBool::new(false);

/// Ask every batch of this process to start no new job (the jobs flying finish).
pub fn request_stop() {
    STOP.store(true, Ordering::SeqCst);
}

/// Whether a stop was asked for.
pub fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

/// Why a journal could not be opened, read or written.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    #[error("cannot {what} {path}: {source}")]
    Io {
        what: &'static str,
        path: PathBuf,
        source: std::io::Error,
    },
    /// A journal of an interrupted batch, opened without `resume`.
    #[error(
        "{path} holds {done} finished runs of an interrupted run of this command: add --resume to fly only the rest, or remove the file to start again"
    )]
    InProgress { path: PathBuf, done: usize },
    /// A journal of another batch (another scenario, seed, count, ...), opened with `resume`.
    #[error("{path} is the journal of a different run ({field} differs): cannot --resume it")]
    Different { path: PathBuf, field: String },
    /// A line that is no result, before the last line (the last may be cut by a kill).
    #[error("{path}, line {line}: not a result of this run: {reason}")]
    Corrupt {
        path: PathBuf,
        line: usize,
        reason: String,
    },
}

fn io(what: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> JournalError {
    let path = path.to_path_buf();
    move |source| JournalError::Io { what, path, source }
}

/// One line of a journal after its header.
#[derive(Serialize, serde::Deserialize)]
struct Line<R> {
    index: usize,
    result: R,
}

/// The results of a batch on disk, one JSON line each, as they end (see the module doc).
pub struct Journal<R> {
    path: PathBuf,
    file: Mutex<std::fs::File>,
    /// The results found in the file when it was opened, by job index.
    found: BTreeMap<usize, R>,
}

impl<R: Serialize + DeserializeOwned> Journal<R> {
    /// Open `path` for the batch `header` describes. A new file gets the header. An existing
    /// one is read back with `resume` (refused if its header differs from `header`, naming the
    /// field; a last line cut short by a kill is dropped) and refused without it.
    pub fn open(path: &Path, header: &impl Serialize, resume: bool) -> Result<Self, JournalError> {
        let ours = serde_json::to_value(header).map_err(|e| JournalError::Io {
            what: "describe the run for",
            path: path.to_path_buf(),
            source: std::io::Error::other(e),
        })?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io("create", dir))?;
        }
        let mut found = BTreeMap::new();
        if path.exists() {
            let (header, lines, good_bytes) = Self::read(path)?;
            if !resume {
                return Err(JournalError::InProgress {
                    path: path.to_path_buf(),
                    done: lines.len(),
                });
            }
            if header != ours {
                return Err(JournalError::Different {
                    path: path.to_path_buf(),
                    field: first_difference(&header, &ours),
                });
            }
            found = lines;
            // drop a last line a kill cut short, so that the next result starts a line
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(io("open", path))?;
            f.set_len(good_bytes).map_err(io("truncate", path))?;
        } else {
            let mut text = serde_json::to_string(&ours).map_err(|e| JournalError::Io {
                what: "write",
                path: path.to_path_buf(),
                source: std::io::Error::other(e),
            })?;
            text.push('\n');
            std::fs::write(path, text).map_err(io("write", path))?;
        }
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(io("open", path))?;
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            found,
        })
    }

    /// The header, the results and the length in bytes of the whole lines that parsed.
    #[allow(clippy::type_complexity)]
    fn read(path: &Path) -> Result<(serde_json::Value, BTreeMap<usize, R>, u64), JournalError> {
        let f = std::fs::File::open(path).map_err(io("read", path))?;
        let mut reader = std::io::BufReader::new(f);
        let mut lines: Vec<String> = Vec::new();
        loop {
            let mut l = String::new();
            let n = reader.read_line(&mut l).map_err(io("read", path))?;
            if n == 0 {
                break;
            }
            lines.push(l);
        }
        let corrupt = |line: usize, reason: String| JournalError::Corrupt {
            path: path.to_path_buf(),
            line,
            reason,
        };
        let last = lines.len();
        let mut good = 0u64;
        let mut header = None;
        let mut results = BTreeMap::new();
        for (k, l) in lines.iter().enumerate() {
            let whole = l.ends_with('\n');
            if k == 0 {
                let h = serde_json::from_str::<serde_json::Value>(l)
                    .map_err(|e| corrupt(1, format!("no header: {e}")))?;
                if !whole {
                    return Err(corrupt(1, "the header line does not end".into()));
                }
                header = Some(h);
                good += l.len() as u64;
                continue;
            }
            match serde_json::from_str::<Line<R>>(l) {
                Ok(r) if whole => {
                    results.insert(r.index, r.result);
                    good += l.len() as u64;
                }
                // the last line, cut short by a kill: dropped (its job is flown again)
                _ if k + 1 == last => {}
                Ok(_) => return Err(corrupt(k + 1, "the line does not end".into())),
                Err(e) => return Err(corrupt(k + 1, e.to_string())),
            }
        }
        let header = header.ok_or_else(|| corrupt(1, "no header line".into()))?;
        Ok((header, results, good))
    }

    /// The results already in the file when it was opened, by job index.
    pub fn found(&self) -> &BTreeMap<usize, R> {
        &self.found
    }

    /// The journal's file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Append job `index`'s result: written, flushed and synced before this returns.
    pub fn record(&self, index: usize, result: &R) -> Result<(), JournalError> {
        let mut text =
            serde_json::to_string(&Line { index, result }).map_err(|e| JournalError::Io {
                what: "write",
                path: self.path.clone(),
                source: std::io::Error::other(e),
            })?;
        text.push('\n');
        let mut f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(text.as_bytes())
            .and_then(|()| f.flush())
            .and_then(|()| f.sync_data())
            .map_err(io("write", &self.path))
    }

    /// The batch is complete and its results are written elsewhere: remove the journal.
    pub fn finish(self) -> Result<(), JournalError> {
        let path = self.path.clone();
        drop(self.file);
        std::fs::remove_file(&path).map_err(io("remove", &path))
    }
}

/// The first top-level field (or the whole value) in which two headers differ.
fn first_difference(a: &serde_json::Value, b: &serde_json::Value) -> String {
    match (a.as_object(), b.as_object()) {
        (Some(a), Some(b)) => a
            .iter()
            .find(|(k, v)| b.get(*k) != Some(*v))
            .map(|(k, _)| k.clone())
            .or_else(|| b.keys().find(|k| !a.contains_key(*k)).cloned())
            .unwrap_or_else(|| "the header".into()),
        _ => "the header".into(),
    }
}

/// How a batch ended.
#[derive(Debug)]
pub enum Outcome<R> {
    /// Every job's result, in job order.
    Complete(Vec<R>),
    /// A stop was asked for: the results of the jobs that finished (by job index; those of a
    /// journal are on disk too), of `total`.
    Interrupted {
        done: BTreeMap<usize, R>,
        total: usize,
    },
}

/// Fly `f` on each of `jobs` in parallel; `on_done` is called once as each job ends (from the
/// worker that flew it). Starts no new job once [`stop_requested`]. The first error any job
/// returns is returned.
pub fn run_plain<J, R, E>(
    jobs: &[J],
    f: impl Fn(&J) -> Result<R, E> + Sync,
    on_done: &(dyn Fn() + Sync),
) -> Result<Outcome<R>, E>
where
    J: Sync,
    R: Send,
    E: Send,
{
    let done = fly((0..jobs.len()).collect(), |i| f(&jobs[i]), on_done)?;
    Ok(outcome(done, jobs.len()))
}

/// [`run_plain`] with a journal: the jobs whose result `journal` already holds are not flown,
/// and each new result is recorded in it as its job ends. The results of the jobs that ended
/// stay in the journal whatever happens after.
pub fn run<J, R, E>(
    jobs: &[J],
    journal: &Journal<R>,
    f: impl Fn(&J) -> Result<R, E> + Sync,
    on_done: &(dyn Fn() + Sync),
) -> Result<Outcome<R>, E>
where
    J: Sync,
    R: Serialize + DeserializeOwned + Clone + Send + Sync,
    E: Send + From<JournalError>,
{
    let todo: Vec<usize> = (0..jobs.len())
        .filter(|i| !journal.found().contains_key(i))
        .collect();
    let flown = fly(
        todo,
        |i| -> Result<R, E> {
            let r = f(&jobs[i])?;
            journal.record(i, &r).map_err(E::from)?;
            Ok(r)
        },
        on_done,
    )?;
    let mut done: BTreeMap<usize, R> = journal
        .found()
        .iter()
        .filter(|(i, _)| **i < jobs.len())
        .map(|(i, r)| (*i, r.clone()))
        .collect();
    done.extend(flown);
    Ok(outcome(done, jobs.len()))
}

/// Fly job `i` for each of `todo` on rayon's pool, none started once a stop was asked for.
fn fly<R: Send, E: Send>(
    todo: Vec<usize>,
    f: impl Fn(usize) -> Result<R, E> + Sync,
    on_done: &(dyn Fn() + Sync),
) -> Result<BTreeMap<usize, R>, E> {
    use rayon::prelude::*;
    let flown: Vec<Result<Option<(usize, R)>, E>> = todo
        .into_par_iter()
        .map(|i| {
            if stop_requested() {
                return Ok(None);
            }
            let r = f(i)?;
            on_done();
            Ok(Some((i, r)))
        })
        .collect();
    let mut done = BTreeMap::new();
    for r in flown {
        if let Some((i, x)) = r? {
            done.insert(i, x);
        }
    }
    Ok(done)
}

fn outcome<R>(done: BTreeMap<usize, R>, total: usize) -> Outcome<R> {
    if done.len() == total {
        Outcome::Complete(done.into_values().collect())
    } else {
        Outcome::Interrupted { done, total }
    }
}

/// The jobs of a batch of `total` that a journal does not yet hold.
pub fn remaining<R>(total: usize, journal: Option<&Journal<R>>) -> usize {
    total - journal.map_or(0, |j| j.found.keys().filter(|&&i| i < total).count())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("qsls-batch-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d.join("journal.jsonl")
    }

    #[derive(Debug, PartialEq)]
    struct E(String);
    impl From<JournalError> for E {
        fn from(e: JournalError) -> Self {
            E(e.to_string())
        }
    }

    #[test]
    fn a_resumed_batch_flies_only_the_missing_jobs_and_ends_with_every_result() {
        let path = tmp("resume");
        let jobs: Vec<u64> = (0..20).collect();
        let square = |x: &u64| Ok::<f64, E>((*x * *x) as f64 / 3.0);
        {
            // an interrupted batch: only the even jobs finished
            let j = Journal::<f64>::open(&path, &("sq", 20), false).unwrap();
            for i in (0..20).step_by(2) {
                j.record(i, &square(&jobs[i]).unwrap()).unwrap();
            }
        }
        // without resume it is refused, naming the count
        let e = Journal::<f64>::open(&path, &("sq", 20), false)
            .err()
            .unwrap();
        assert!(e.to_string().contains("10 finished runs"), "{e}");
        // another batch's journal is refused
        let e = Journal::<f64>::open(&path, &("sq", 21), true)
            .err()
            .unwrap();
        assert!(matches!(e, JournalError::Different { .. }), "{e}");
        let j = Journal::<f64>::open(&path, &("sq", 20), true).unwrap();
        assert_eq!(j.found().len(), 10);
        let flown = std::sync::atomic::AtomicUsize::new(0);
        let out = run(&jobs, &j, square, &|| {
            flown.fetch_add(1, Ordering::SeqCst);
        })
        .unwrap();
        assert_eq!(flown.load(Ordering::SeqCst), 10);
        let Outcome::Complete(all) = out else {
            panic!("not complete")
        };
        let expected: Vec<f64> = jobs.iter().map(|x| square(x).unwrap()).collect();
        assert_eq!(all, expected);
        j.finish().unwrap();
        assert!(!path.exists());
    }

    #[test]
    fn a_last_line_cut_by_a_kill_is_dropped_and_flown_again() {
        let path = tmp("cut");
        {
            let j = Journal::<Vec<f64>>::open(&path, &"h", false).unwrap();
            j.record(0, &vec![1.0, 2.0]).unwrap();
            j.record(1, &vec![3.0]).unwrap();
        }
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str("{\"index\":2,\"resu");
        std::fs::write(&path, &text).unwrap();
        let j = Journal::<Vec<f64>>::open(&path, &"h", true).unwrap();
        assert_eq!(j.found().keys().copied().collect::<Vec<_>>(), vec![0, 1]);
        j.record(2, &vec![5.0]).unwrap();
        drop(j);
        let j = Journal::<Vec<f64>>::open(&path, &"h", true).unwrap();
        assert_eq!(j.found()[&2], vec![5.0]);
        // a bad line before the last is an error naming its line
        let mut text = std::fs::read_to_string(&path).unwrap();
        text = text.replacen("{\"index\":1", "{\"inde\":1", 1);
        std::fs::write(&path, &text).unwrap();
        let e = Journal::<Vec<f64>>::open(&path, &"h", true).err().unwrap();
        assert!(e.to_string().contains("line 3"), "{e}");
    }
}
