//! A second core for the scans of one front: a helper thread takes the odd half of each
//! scan's circles while the front's own thread works on the even half.
//!
//! A scan lasts a few microseconds, too short for a task pool (waking a sleeping worker
//! costs as much as the scan), so the helper waits for work spinning, and sleeps only
//! after a while without any. Each half is posted as a job the helper claims; the front's
//! thread, done with its own half, takes a job the helper has not claimed and does it
//! itself, so that a helper without a core (more threads than cores) costs one atomic
//! operation per job, never a wait. Both halves are computed the same way whoever does
//! them, and merged in a fixed order ([`Found::merge`]): the packing is the same with or
//! without the helper, bit for bit ([`Scan::run`] does the same on one thread).
//!
//! `std` has what this needs (atomics, a mutex, parking); a channel or a pool crate would
//! add the waking cost this avoids.

use super::arcs::{CircleArcs, FrontArcs, Part};
use super::candidates::{Found, Scan, ScanSpec};
use super::Field;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::thread::Thread;
use std::time::Duration;

/// The low bits of [`Channel::word`]: the state of job `word >> 2`.
const POSTED: u64 = 0;
const CLAIMED: u64 = 1;
const DONE: u64 = 2;
const TAKEN: u64 = 3;
/// Polls of an idle helper before it sleeps, and how long it sleeps at most (it is woken
/// when a job is posted).
const SPINS_BEFORE_SLEEP: u32 = 1 << 16;
const SLEEP: Duration = Duration::from_millis(2);
/// Polls of the front's thread waiting for a claimed half before it yields its core.
const SPINS_BEFORE_YIELD: u32 = 1 << 10;

/// What a job asks of the helper's half.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Task {
    /// Whether the nearest neighbours' circles of the odd half are covered.
    Covered,
    /// The best candidate on the odd half's circles.
    Scan,
}

/// A posted job and its answer.
#[derive(Debug)]
struct Job {
    task: Task,
    spec: Option<ScanSpec>,
    nb: Vec<[f64; 5]>,
    /// Counts the copies of `nb` (the helper prepares its arcs once per copy).
    copy: u64,
    covered: bool,
    found: Found,
}

/// What the front's thread and the helper share.
#[derive(Debug)]
pub(super) struct Channel {
    /// `id << 2 | state` of the latest job.
    word: AtomicU64,
    /// Set while the helper's covering half is no longer needed.
    abort: AtomicBool,
    stop: AtomicBool,
    sleeping: AtomicBool,
    job: Mutex<Job>,
}

impl Default for Channel {
    fn default() -> Self {
        Channel {
            word: AtomicU64::new(TAKEN),
            abort: AtomicBool::new(false),
            stop: AtomicBool::new(false),
            sleeping: AtomicBool::new(false),
            job: Mutex::new(Job {
                task: Task::Scan,
                spec: None,
                nb: Vec::new(),
                copy: 0,
                covered: false,
                found: Found::default(),
            }),
        }
    }
}

impl Channel {
    /// Tell the helper to return, and wake it.
    pub fn stop(&self, helper: &Thread) {
        self.stop.store(true, Ordering::SeqCst);
        helper.unpark();
    }
}

/// The helper's loop: claim each posted job, do its half, until stopped.
pub(super) fn serve<F: Field<3> + ?Sized>(chan: &Channel, field: &F) {
    let mut arcs = FrontArcs::default();
    let mut scratch = CircleArcs::default();
    let mut idle = 0u32;
    let mut prepared = 0u64;
    loop {
        if chan.stop.load(Ordering::Acquire) {
            return;
        }
        let w = chan.word.load(Ordering::Acquire);
        if w & 3 == POSTED && chan.word.compare_exchange(w, w | CLAIMED, Ordering::AcqRel, Ordering::Acquire).is_ok() {
            {
                let mut job = chan.job.lock().unwrap_or_else(|e| e.into_inner());
                let job = &mut *job;
                if let Some(spec) = job.spec {
                    if prepared != job.copy {
                        arcs.prepare(spec.c0, spec.d0, &job.nb, spec.r, spec.eps);
                        prepared = job.copy;
                    }
                    let scan = Scan { field, nb: &job.nb, arcs: &arcs, s: spec };
                    match job.task {
                        Task::Covered => {
                            let abort = || chan.abort.load(Ordering::Relaxed);
                            job.covered = scan.covered(Part::half(1), &mut scratch, &abort);
                        }
                        Task::Scan => job.found = scan.part(Part::half(1), &mut scratch),
                    }
                }
            }
            chan.word.store((w & !3) | DONE, Ordering::Release);
            idle = 0;
            continue;
        }
        idle += 1;
        if idle < SPINS_BEFORE_SLEEP {
            std::hint::spin_loop();
            continue;
        }
        chan.sleeping.store(true, Ordering::SeqCst);
        if chan.word.load(Ordering::SeqCst) & 3 != POSTED && !chan.stop.load(Ordering::SeqCst) {
            std::thread::park_timeout(SLEEP);
        }
        chan.sleeping.store(false, Ordering::SeqCst);
        idle = 0;
    }
}

/// The front's side of the channel.
#[derive(Debug)]
pub(super) struct Helper<'c> {
    chan: &'c Channel,
    thread: Thread,
    id: u64,
}

impl<'c> Helper<'c> {
    pub fn new(chan: &'c Channel, thread: Thread) -> Self {
        Helper { chan, thread, id: 0 }
    }

    /// Post `task` for the odd half of `scan` (its neighbours copied when `copy`).
    fn post<F: Field<3> + ?Sized>(&mut self, task: Task, scan: &Scan<'_, F>, copy: bool) {
        {
            let mut job = self.chan.job.lock().unwrap_or_else(|e| e.into_inner());
            job.task = task;
            job.spec = Some(scan.s);
            if copy {
                job.nb.clear();
                job.nb.extend_from_slice(scan.nb);
                job.copy += 1;
            }
        }
        self.chan.abort.store(false, Ordering::Relaxed);
        self.id += 1;
        self.chan.word.store(self.id << 2 | POSTED, Ordering::SeqCst);
        if self.chan.sleeping.load(Ordering::SeqCst) {
            self.thread.unpark();
        }
    }

    /// Take the posted job back if the helper has not claimed it (true: do it here);
    /// otherwise wait until the helper is done with it.
    fn take_or_wait(&self) -> bool {
        let posted = self.id << 2 | POSTED;
        if self.chan.word.compare_exchange(posted, self.id << 2 | TAKEN, Ordering::AcqRel, Ordering::Acquire).is_ok() {
            return true;
        }
        let mut polls = 0u32;
        while self.chan.word.load(Ordering::Acquire) != self.id << 2 | DONE {
            polls += 1;
            if polls < SPINS_BEFORE_YIELD {
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
        }
        false
    }

    /// [`Scan::run`], its odd halves offered to the helper (a scan for any valid
    /// candidate, usually short, stays on this thread).
    pub fn run<F: Field<3> + ?Sized>(&mut self, scan: &Scan<'_, F>, arcs: &mut CircleArcs) -> Found {
        if scan.s.any {
            return scan.run(arcs);
        }
        let mut copied = false;
        if scan.has_proof() {
            self.post(Task::Covered, scan, true);
            copied = true;
            let mine = scan.covered(Part::half(0), arcs, &|| false);
            if !mine {
                self.chan.abort.store(true, Ordering::Relaxed);
            }
            let theirs = if self.take_or_wait() {
                mine && scan.covered(Part::half(1), arcs, &|| false)
            } else {
                self.chan.job.lock().unwrap_or_else(|e| e.into_inner()).covered
            };
            if mine && theirs {
                return Found::default();
            }
        }
        self.post(Task::Scan, scan, !copied);
        let mine = scan.part(Part::half(0), arcs);
        let theirs = if self.take_or_wait() {
            scan.part(Part::half(1), arcs)
        } else {
            self.chan.job.lock().unwrap_or_else(|e| e.into_inner()).found
        };
        mine.merge(theirs, scan.s.contacts)
    }
}
