//! Progress and text from a study to whoever runs it ([`Observer`], the one convention every
//! study uses), and independent cases on rayon's pool with their summed progress reported from
//! the calling thread ([`map_with_progress`]): the observer (progress bars, printing) stays on
//! the thread that owns it and needs no `Sync`, and results come back in input order whatever
//! the scheduling, so the outputs do not depend on the number of threads.

use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use rayon::prelude::{IntoParallelRefIterator as _, ParallelIterator as _};

/// Receives a study's progress and text; the command line draws bars and prints, Python and
/// the report stay quiet.
pub trait Observer {
    /// A unit of work of `steps` steps starts (a case's samples, a sweep's runs).
    fn case_started(&self, _label: &str, _steps: usize) {}
    /// `done` steps of the current unit have run.
    fn case_progress(&self, _done: usize) {}
    /// The current unit ended.
    fn case_finished(&self) {}
    /// A block of text for the reader (a record's header and table, a study's findings).
    fn report(&self, _text: &str) {}
    /// A legal but suspicious input (also kept in the study's `summary.json`).
    fn warn(&self, _text: &str) {}
}

/// An observer that ignores everything.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;

impl Observer for Quiet {}

/// How often the calling thread refreshes the progress while the cases run.
const PROGRESS_REFRESH: Duration = Duration::from_millis(100);

/// The observer one case runs with: it adds the case's progress to the shared count and
/// drops text (paced cases, the only ones that report text, are run one by one instead).
/// Public so that the zero-allocation tests can run a loop with the very observer the runner
/// gives it.
pub struct CaseProgress<'a> {
    total: &'a AtomicUsize,
    reported: Cell<usize>,
}

impl<'a> CaseProgress<'a> {
    /// A case adding its progress to `total`.
    #[must_use]
    pub fn new(total: &'a AtomicUsize) -> Self {
        Self { total, reported: Cell::new(0) }
    }
}

impl Observer for CaseProgress<'_> {
    fn case_progress(&self, done: usize) {
        let new = done.saturating_sub(self.reported.replace(done.max(self.reported.get())));
        self.total.fetch_add(new, Ordering::Relaxed);
    }
}

/// `work(item, progress)` for every item, in parallel; `steps_each` samples per item feed one
/// progress count of `items.len() × steps_each`, reported to `observer` as `label`. Results
/// are in the order of `items`.
pub fn map_with_progress<T, R, F>(
    items: &[T],
    steps_each: usize,
    label: &str,
    observer: &dyn Observer,
    work: F,
) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(&T, &dyn Observer) -> R + Sync,
{
    observer.case_started(label, items.len() * steps_each);
    let counter = AtomicUsize::new(0);
    let total = &counter;
    let work = &work;
    let run_item = move |item: &T| {
        let progress = CaseProgress::new(total);
        let r = work(item, &progress);
        // The rest of the case (the loop reports every 65 536 samples).
        progress.case_progress(steps_each);
        r
    };
    if rayon::current_thread_index().is_some() {
        // Nested in a parallel map already (a sweep's run): this thread is a pool worker,
        // which must help with the items (work stealing) rather than block on a channel
        // while they wait in the queue for a free worker, which with every worker blocked
        // would never come. The progress is reported once, at the end.
        let results: Vec<R> = items.par_iter().map(run_item).collect();
        observer.case_progress(total.load(Ordering::Relaxed));
        observer.case_finished();
        return results;
    }
    let results = std::thread::scope(|scope| {
        let (sender, receiver) = mpsc::channel();
        let worker = scope.spawn(move || {
            let results: Vec<R> = items.par_iter().map(run_item).collect();
            // The receiver outlives this thread's scope; a failed send cannot happen.
            let _ = sender.send(results);
        });
        loop {
            match receiver.recv_timeout(PROGRESS_REFRESH) {
                Ok(results) => break results,
                Err(mpsc::RecvTimeoutError::Timeout) => observer.case_progress(total.load(Ordering::Relaxed)),
                Err(mpsc::RecvTimeoutError::Disconnected) => match worker.join() {
                    Err(panic) => std::panic::resume_unwind(panic),
                    Ok(()) => unreachable!("the worker sends its results before it ends"),
                },
            }
        }
    });
    observer.case_progress(total.load(Ordering::Relaxed));
    observer.case_finished();
    results
}

#[cfg(test)]
mod tests {
    use std::sync::Mutex;

    use super::*;

    #[derive(Default)]
    struct Log(Mutex<Vec<(String, usize)>>);

    impl Observer for Log {
        fn case_started(&self, label: &str, steps: usize) {
            self.0.lock().unwrap().push((label.to_owned(), steps));
        }
        fn case_progress(&self, done: usize) {
            self.0.lock().unwrap().push(("progress".to_owned(), done));
        }
    }

    #[test]
    fn results_keep_input_order_and_progress_reaches_the_total() {
        let items: Vec<u64> = (0..37).collect();
        let log = Log::default();
        let out = map_with_progress(&items, 1000, "cases", &log, |i, progress| {
            progress.case_progress(0);
            progress.case_progress(400);
            // Heavier work for early items, so they finish last.
            let spin = (0..(40 - i) * 20_000).fold(*i, |a, b| a.wrapping_mul(31).wrapping_add(b));
            std::hint::black_box(spin);
            i * i
        });
        assert_eq!(out, items.iter().map(|i| i * i).collect::<Vec<_>>());
        let log = log.0.into_inner().unwrap();
        assert_eq!(log[0], ("cases".to_owned(), 37_000));
        assert_eq!(log.last(), Some(&("progress".to_owned(), 37_000)));
        let counts: Vec<usize> = log[1..].iter().map(|(_, n)| *n).collect();
        assert!(counts.windows(2).all(|w| w[0] <= w[1]), "{counts:?}");
    }

    use super::Quiet as Silent;

    #[test]
    fn a_map_nested_in_a_map_finishes() {
        // As a sweep does: the outer map from a plain thread, each of its items (one per pool
        // worker at a time, more items than workers) mapping its own inner items. Before the
        // nested path every worker blocked on its inner map's channel while the inner items
        // waited in the queue for a free worker: a hang.
        let outer: Vec<u64> = (0..64).collect();
        let out = map_with_progress(&outer, 1, "outer", &Silent, |&i, _| {
            let inner: Vec<u64> = (0..4).collect();
            map_with_progress(&inner, 10, "inner", &Silent, |&j, _| i * 10 + j).iter().sum::<u64>()
        });
        assert_eq!(out, outer.iter().map(|i| 40 * i + 6).collect::<Vec<_>>());
    }
}
