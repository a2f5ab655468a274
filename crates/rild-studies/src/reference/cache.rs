//! The process-wide cache of linear references at unit scale (issue 38): the runs of a sweep,
//! of `rild.run` and of `cargo xtask bench --per-run` that share a structure, a record, a step
//! and a reference element solve it once, not once per scale and controller. An entry is keyed
//! by everything the solve reads, the unit-scale ground motion bit for bit; a thread asking for
//! an entry another is solving waits for it rather than solving it twice.
//!
//! A solve must not use rayon: the callers are rayon workers (the runs of a sweep, a record's
//! two references side by side), and one waiting inside a rayon join for its other half could
//! take up a run that waits for the entry it is itself solving.

use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use crate::StudyError;
use crate::signals::Signals;

/// Most bytes of series the cache holds (the least recently used entries go first): a 300 s
/// record at 1 kHz is about 12 MB an entry, so a sweep's two parallel records and their two
/// references each fit several times over.
const MAX_BYTES: usize = 192 << 20;

/// Everything a reference depends on.
#[derive(Debug)]
pub(super) struct Key {
    /// The structure (`Debug` holds every field: matrices, links, heights, labels, laws).
    pub structure: String,
    /// The reference element, its link, the kept floors and the engineering options.
    pub what: String,
    /// The step's bits.
    pub dt_bits: u64,
    /// The unit-scale ground motion.
    pub ground: Vec<f64>,
}

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        self.dt_bits == other.dt_bits
            && self.what == other.what
            && self.ground.len() == other.ground.len()
            && self.ground.iter().zip(&other.ground).all(|(a, b)| a.to_bits() == b.to_bits())
            && self.structure == other.structure
    }
}

/// A solve, once it is done (`None`: it failed; the caller solves again for its error).
type Slot = Arc<OnceLock<Option<Arc<Signals>>>>;

struct Entry {
    key: Key,
    slot: Slot,
    bytes: usize,
}

static CACHE: Mutex<Vec<Entry>> = Mutex::new(Vec::new());

/// The unit-scale reference of `key`: from the cache, or from `solve` (then kept, the least
/// recently used entries dropped past [`MAX_BYTES`]). An error is not kept: a run that waited
/// for a solve that failed solves again for its own error.
pub(super) fn get_or_solve(
    key: Key,
    solve: impl FnOnce() -> Result<Signals, StudyError>,
) -> Result<Arc<Signals>, StudyError> {
    let slot = {
        let mut cache = CACHE.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(i) = cache.iter().position(|e| e.key == key) {
            // Most recently used last.
            let e = cache.remove(i);
            let slot = e.slot.clone();
            cache.push(e);
            slot
        } else {
            let slot = Slot::default();
            cache.push(Entry { key, slot: slot.clone(), bytes: 0 });
            slot
        }
    };
    let mut solve = Some(solve);
    let mut failure = None;
    let solved = slot.get_or_init(|| match solve.take().map(|f| f()) {
        Some(Ok(s)) => Some(Arc::new(s)),
        Some(Err(e)) => {
            failure = Some(e);
            None
        }
        None => None,
    });
    let mut cache = CACHE.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(signals) = solved {
        if let Some(e) = cache.iter_mut().find(|e| Arc::ptr_eq(&e.slot, &slot)) {
            e.bytes = signals.series_bytes() + e.key.ground.len() * 8;
        }
        let mut total: usize = cache.iter().map(|e| e.bytes).sum();
        while total > MAX_BYTES && !cache.is_empty() {
            total -= cache.remove(0).bytes;
        }
        return Ok(signals.clone());
    }
    cache.retain(|e| !Arc::ptr_eq(&e.slot, &slot));
    drop(cache);
    match (failure, solve) {
        (Some(e), _) => Err(e),
        (None, Some(f)) => f().map(Arc::new),
        // Not reached: a solve that ran and failed left its error in `failure`.
        (None, None) => Err(StudyError::Analysis {
            context: "noncausal reference",
            source: rild_structures::AnalysisError::Signal("the cached solve failed".into()),
        }),
    }
}

/// Entries and bytes the cache holds (for tests).
#[cfg(test)]
pub(super) fn held() -> (usize, usize) {
    let cache = CACHE.lock().unwrap_or_else(PoisonError::into_inner);
    (cache.len(), cache.iter().map(|e| e.bytes).sum())
}
