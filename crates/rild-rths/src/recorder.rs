//! Preallocated recorders: every channel gets its full capacity when the simulation is built,
//! and the memory is resident from then (written once, or reused from a dropped recorder), so
//! recording a step neither allocates nor takes a page fault (a first touch of a fresh page
//! costs about a microsecond: at 24 channels that was a fifth of the step).

use rild_dsp::offline::pool::BufferPool;

use crate::channel::Channel;

/// Buffers of dropped recorders, kept for the next ones: a fresh buffer's first touch is a
/// page fault per page, and for the main job's 24 recorders of 72 MB that was a tenth of its
/// time. A reused buffer is resident already. At most 256 MB are kept, so what a process holds
/// after its runs stays bounded.
static POOL: BufferPool<f64> = BufferPool::new(256 << 20);

/// A buffer of exactly `len` samples, resident (`BufferPool::take_any`). What a pooled buffer
/// held before is left in place: only rows recorded since are ever read.
fn resident_buffer(len: usize) -> Vec<f64> {
    POOL.take_any(len, 0.0)
}

/// Recorder of typed [`Channel`]s for up to `capacity` steps. Samples are stored row by row
/// (one step's channels side by side), so recording a step is one sequential write; columns
/// are gathered when read, after the run.
#[derive(Clone, Debug)]
pub struct Recorder {
    channels: Vec<Channel>,
    names: Vec<String>,
    /// `capacity × channels`, row-major, resident from construction; `len` rows recorded.
    rows: Vec<f64>,
    len: usize,
    capacity: usize,
}

impl Recorder {
    /// Allocates (or reuses) and touches `capacity` samples for each channel; `dof_labels` name
    /// the DOFs in the column names (SI units in the suffix, as they head the CSV columns).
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
        let rows = resident_buffer(capacity * channels.len());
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

    /// The recorded rows, row-major (one step's channels side by side, in
    /// [`Self::channels`]' order), and the values per row: for a reader that wants whole rows,
    /// which need no gathering.
    pub fn rows(&self) -> (&[f64], usize) {
        let width = self.names.len();
        (&self.rows[..self.len * width], width)
    }

    /// Where `channel` sits in a row, if it is recorded.
    pub fn position(&self, channel: Channel) -> Option<usize> {
        self.channels.iter().position(|c| *c == channel)
    }

    /// Column names (with units) in channel order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The recorded samples of `channel`, if it is recorded.
    pub fn column(&self, channel: Channel) -> Option<Vec<f64>> {
        Some(self.gather(self.position(channel)?))
    }

    /// The recorded samples of every channel, in channel order.
    pub fn columns(&self) -> impl Iterator<Item = Vec<f64>> + '_ {
        (0..self.names.len()).map(|i| self.gather(i))
    }

    /// The recorded samples of each of `wanted` (`None` where a channel is not recorded),
    /// gathered in one pass over the record: one [`Self::column`] per channel would stream the
    /// whole interleaved record from memory once per channel.
    pub fn columns_of(&self, wanted: &[Channel]) -> Vec<Option<Vec<f64>>> {
        let mut out: Vec<Option<Vec<f64>>> =
            wanted.iter().map(|w| self.channels.contains(w).then(|| Vec::with_capacity(self.len))).collect();
        self.for_each_block(wanted, |block| {
            for (column, samples) in out.iter_mut().zip(block) {
                if let Some(column) = column {
                    column.extend_from_slice(samples);
                }
            }
        });
        out
    }

    /// Calls `each` with consecutive blocks of the record, in order, each as one slice per
    /// channel of `wanted` (empty where a channel is not recorded), all of the same length:
    /// one pass over the record, holding only a block of each wanted channel, for a reduction
    /// (peaks, sums) over many channels that need not all be kept.
    pub fn for_each_block(&self, wanted: &[Channel], mut each: impl FnMut(&[&[f64]])) {
        // Rows per block: a block of the record (here at most a few hundred kB) stays in
        // cache while each wanted channel is copied out of it.
        const BLOCK_ROWS: usize = 1024;
        let channels = self.names.len();
        if channels == 0 || self.len == 0 {
            return;
        }
        let index: Vec<Option<usize>> = wanted.iter().map(|&w| self.position(w)).collect();
        let mut buffers: Vec<Vec<f64>> = index.iter().map(|_| Vec::with_capacity(BLOCK_ROWS)).collect();
        for block in self.rows[..self.len * channels].chunks(BLOCK_ROWS * channels) {
            for (buffer, i) in buffers.iter_mut().zip(&index) {
                buffer.clear();
                if let Some(i) = i {
                    buffer.extend(block.chunks_exact(channels).map(|row| row[*i]));
                }
            }
            let slices: Vec<&[f64]> = buffers.iter().map(Vec::as_slice).collect();
            each(&slices);
        }
    }

    fn gather(&self, channel: usize) -> Vec<f64> {
        let channels = self.names.len();
        self.rows[..self.len * channels].chunks_exact(channels).map(|row| row[channel]).collect()
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        POOL.give(std::mem::take(&mut self.rows));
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

    /// A recorder built on a dropped one's buffer reads back only what it recorded itself,
    /// whatever the dropped one held, for a smaller and a larger capacity.
    #[test]
    fn a_reused_buffer_shows_nothing_of_its_last_run() {
        let channels = [Channel::Time, Channel::DesiredForce];
        let mut old = Recorder::new(&channels, &[], 50);
        for k in 0..50 {
            old.record(&[f64::from(k), 99.0]);
        }
        drop(old);
        for capacity in [10, 80] {
            let mut r = Recorder::new(&channels, &[], capacity);
            assert!(r.is_empty());
            r.record(&[1.0, 2.0]);
            r.record(&[3.0, 4.0]);
            assert_eq!(r.columns_of(&channels), [Some(vec![1.0, 3.0]), Some(vec![2.0, 4.0])]);
            assert_eq!(r.columns().map(|c| c.len()).collect::<Vec<_>>(), [2, 2]);
        }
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
        // The blocks: in order, equally long across channels, empty for an unrecorded one.
        let mut lengths = Vec::new();
        let mut velocity = Vec::new();
        r.for_each_block(&[Channel::Velocity(0), Channel::Velocity(7)], |block| {
            assert_eq!(block.len(), 2);
            assert!(block[1].is_empty());
            lengths.push(block[0].len());
            velocity.extend_from_slice(block[0]);
        });
        assert_eq!(lengths, [1024, 1024, 452]);
        assert_eq!(Some(velocity), r.column(Channel::Velocity(0)));
    }
}
