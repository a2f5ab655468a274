//! Preallocated recorders: every channel gets its full capacity when the simulation is built,
//! and the memory is written once there, so recording a step neither allocates nor takes a
//! page fault (a first touch of a fresh page costs about a microsecond: at 24 channels that
//! was a fifth of the step).

/// Column-major recorder of `channels` signals for up to `capacity` steps.
#[derive(Clone, Debug)]
pub struct Recorder {
    names: Vec<String>,
    /// Each column is `capacity` long from the start; `len` of them are recorded.
    columns: Vec<Vec<f64>>,
    len: usize,
    capacity: usize,
}

impl Recorder {
    /// Allocates and touches `capacity` samples for each named channel. Names carry SI units
    /// (`x_base_m`, `f_measured_n`), as they head the CSV columns.
    ///
    /// ```
    /// use rild_rths::recorder::Recorder;
    /// let mut r = Recorder::new(&["time_s", "x_m"], 10);
    /// r.record(&[0.0, 1.5]);
    /// assert_eq!(r.column("x_m"), Some(&[1.5][..]));
    /// ```
    pub fn new<S: AsRef<str>>(names: &[S], capacity: usize) -> Self {
        let touched = || {
            let mut column = Vec::with_capacity(capacity);
            // `resize` writes every element (unlike `vec![0.0; n]`, which maps zero pages
            // lazily), so the pages are resident before the run.
            column.resize(capacity, 0.0);
            column
        };
        Self {
            names: names.iter().map(|n| n.as_ref().to_owned()).collect(),
            columns: names.iter().map(|_| touched()).collect(),
            len: 0,
            capacity,
        }
    }

    /// Appends one sample per channel; `values.len()` must equal the channel count (checked in
    /// debug builds). Beyond capacity the sample is dropped (never reallocates); returns
    /// whether it was stored.
    pub fn record(&mut self, values: &[f64]) -> bool {
        self.record_parts(&[values])
    }

    /// Like [`Self::record`], with the row given as consecutive parts (so a caller can pass
    /// its fixed channels and a state vector without copying them into one buffer first).
    pub fn record_parts(&mut self, parts: &[&[f64]]) -> bool {
        debug_assert_eq!(
            parts.iter().map(|p| p.len()).sum::<usize>(),
            self.columns.len(),
            "recorder: wrong number of channels"
        );
        let k = self.len;
        if k >= self.capacity {
            return false;
        }
        let mut columns = self.columns.iter_mut();
        for part in parts {
            for (v, column) in part.iter().zip(&mut columns) {
                if let Some(slot) = column.get_mut(k) {
                    *slot = *v;
                }
            }
        }
        self.len += 1;
        true
    }

    /// Number of steps recorded.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing has been recorded.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Channel names in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The recorded samples of channel `name`, if it exists.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        self.columns.get(i).map(|c| &c[..self.len])
    }

    /// The recorded samples of every channel, in channel order.
    pub fn columns(&self) -> impl Iterator<Item = &[f64]> {
        self.columns.iter().map(|c| &c[..self.len])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_up_to_capacity_then_drops() {
        let mut r = Recorder::new(&["a", "b", "c"], 2);
        assert!(r.record_parts(&[&[1.0], &[2.0, 3.0]]));
        assert!(r.record(&[4.0, 5.0, 6.0]));
        assert!(!r.record(&[7.0, 8.0, 9.0]));
        assert_eq!(r.len(), 2);
        assert_eq!(r.column("a"), Some(&[1.0, 4.0][..]));
        assert_eq!(r.column("c"), Some(&[3.0, 6.0][..]));
        assert_eq!(r.column("d"), None);
        assert_eq!(r.columns().map(<[f64]>::len).collect::<Vec<_>>(), [2, 2, 2]);
    }
}
