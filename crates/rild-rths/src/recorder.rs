//! Preallocated recorders: every channel gets its full capacity when the simulation is built,
//! and the memory is written once there, so recording a step neither allocates nor takes a
//! page fault (a first touch of a fresh page costs about a microsecond: at 24 channels that
//! was a fifth of the step).

use crate::channel::Channel;

/// Recorder of typed [`Channel`]s for up to `capacity` steps. Samples are stored row by row
/// (one step's channels side by side), so recording a step is one sequential write; columns
/// are gathered when read, after the run.
#[derive(Clone, Debug)]
pub struct Recorder {
    channels: Vec<Channel>,
    names: Vec<String>,
    /// `capacity × channels`, row-major, allocated and touched up front; `len` rows recorded.
    rows: Vec<f64>,
    len: usize,
    capacity: usize,
}

impl Recorder {
    /// Allocates and touches `capacity` samples for each channel; `dof_labels` name the DOFs
    /// in the column names (SI units in the suffix, as they head the CSV columns).
    ///
    /// ```
    /// use rild_rths::channel::Channel;
    /// use rild_rths::recorder::Recorder;
    /// let mut r = Recorder::new(&[Channel::Time, Channel::Displacement(0)], &["base".to_owned()], 10);
    /// r.record(&[0.0, 1.5]);
    /// assert_eq!(r.column(Channel::Displacement(0)), Some(vec![1.5]));
    /// assert_eq!(r.names(), ["time_s", "x_base_m"]);
    /// ```
    pub fn new(channels: &[Channel], dof_labels: &[String], capacity: usize) -> Self {
        let mut rows = Vec::with_capacity(capacity * channels.len());
        // `resize` writes every element (unlike `vec![0.0; n]`, which maps zero pages
        // lazily), so the pages are resident before the run.
        rows.resize(capacity * channels.len(), 0.0);
        Self {
            channels: channels.to_vec(),
            names: channels.iter().map(|c| c.column_name(dof_labels)).collect(),
            rows,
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
    #[inline]
    pub fn record_parts(&mut self, parts: &[&[f64]]) -> bool {
        let channels = self.names.len();
        debug_assert_eq!(
            parts.iter().map(|p| p.len()).sum::<usize>(),
            channels,
            "recorder: wrong number of channels"
        );
        if self.len >= self.capacity {
            return false;
        }
        let start = self.len * channels;
        let Some(mut row) = self.rows.get_mut(start..start + channels) else {
            return false;
        };
        for part in parts {
            let n = part.len().min(row.len());
            let (head, rest) = row.split_at_mut(n);
            head.copy_from_slice(&part[..n]);
            row = rest;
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

    /// The channels in recording order.
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }

    /// Column names (with units) in channel order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The recorded samples of `channel`, if it is recorded.
    pub fn column(&self, channel: Channel) -> Option<Vec<f64>> {
        let i = self.channels.iter().position(|c| *c == channel)?;
        Some(self.gather(i))
    }

    /// The recorded samples of every channel, in channel order.
    pub fn columns(&self) -> impl Iterator<Item = Vec<f64>> + '_ {
        (0..self.names.len()).map(|i| self.gather(i))
    }

    /// The recorded samples of each of `wanted` (`None` where a channel is not recorded),
    /// gathered in one pass over the record: one [`Self::column`] per channel would stream the
    /// whole interleaved record from memory once per channel.
    pub fn columns_of(&self, wanted: &[Channel]) -> Vec<Option<Vec<f64>>> {
        // Rows per block: a block of the record (here at most a few hundred kB) stays in
        // cache while each wanted channel is copied out of it.
        const BLOCK_ROWS: usize = 1024;
        let channels = self.names.len();
        let index: Vec<Option<usize>> =
            wanted.iter().map(|w| self.channels.iter().position(|c| c == w)).collect();
        let mut out: Vec<Option<Vec<f64>>> =
            index.iter().map(|i| i.map(|_| Vec::with_capacity(self.len))).collect();
        if channels == 0 {
            return out;
        }
        for block in self.rows[..self.len * channels].chunks(BLOCK_ROWS * channels) {
            for (column, i) in out.iter_mut().zip(&index) {
                if let (Some(column), Some(i)) = (column, i) {
                    column.extend(block.chunks_exact(channels).map(|row| row[*i]));
                }
            }
        }
        out
    }

    fn gather(&self, channel: usize) -> Vec<f64> {
        let channels = self.names.len();
        self.rows[..self.len * channels].chunks_exact(channels).map(|row| row[channel]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_up_to_capacity_then_drops() {
        let [a, b, c, d] = [Channel::Time, Channel::DesiredForce, Channel::Velocity(0), Channel::Velocity(1)];
        let mut r = Recorder::new(&[a, b, c], &[], 2);
        assert!(r.record_parts(&[&[1.0], &[2.0, 3.0]]));
        assert!(r.record(&[4.0, 5.0, 6.0]));
        assert!(!r.record(&[7.0, 8.0, 9.0]));
        assert_eq!(r.len(), 2);
        assert_eq!(r.column(a), Some(vec![1.0, 4.0]));
        assert_eq!(r.column(c), Some(vec![3.0, 6.0]));
        assert_eq!(r.column(d), None);
        assert_eq!(r.names(), ["time_s", "desired_force_n", "v_0_m_per_s"]);
        assert_eq!(r.columns().map(|c| c.len()).collect::<Vec<_>>(), [2, 2, 2]);
        assert_eq!(
            r.columns_of(&[c, d, a, c]),
            [Some(vec![3.0, 6.0]), None, Some(vec![1.0, 4.0]), Some(vec![3.0, 6.0])]
        );
    }

    #[test]
    fn one_pass_gather_equals_column_by_column_across_blocks() {
        // More rows than one block, and a partial last block.
        let channels = [Channel::Time, Channel::DesiredForce, Channel::Velocity(0)];
        let rows = 2500;
        let mut r = Recorder::new(&channels, &[], rows);
        for k in 0..rows {
            let k = k as f64;
            r.record(&[k, -k, 0.5 * k]);
        }
        let once = r.columns_of(&channels);
        for (c, got) in channels.iter().zip(once) {
            assert_eq!(got, r.column(*c));
        }
    }
}
