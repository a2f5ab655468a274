//! A process-wide pool of large buffers, bounded in bytes: a fresh buffer's first touch is a
//! page fault per page (on a virtual machine, several times the cost of writing it), so the
//! recorders hand theirs back for the next run to reuse. (Pooling the frequency-domain solves'
//! buffers as well was measured and dropped: the main job held 130 MB more and ran no faster,
//! the allocator reusing that memory for the cases anyway.)

use std::sync::{Mutex, PoisonError};

/// Buffers of `T` kept for reuse, at most `bound_bytes` of them.
pub struct BufferPool<T> {
    buffers: Mutex<Vec<Vec<T>>>,
    bound_bytes: usize,
}

impl<T: Copy> BufferPool<T> {
    /// An empty pool that keeps at most `bound_bytes`.
    pub const fn new(bound_bytes: usize) -> Self {
        Self { buffers: Mutex::new(Vec::new()), bound_bytes }
    }

    /// A buffer of exactly `len` values whose content is unspecified (what a pooled buffer
    /// held, zeros if fresh): for one the caller overwrites whole. Every page is written, so
    /// resident, before it is returned.
    pub fn take_any(&self, len: usize, zero: T) -> Vec<T> {
        let mut buffer = take_fitting(&mut self.buffers.lock().unwrap_or_else(PoisonError::into_inner), len);
        buffer.truncate(len);
        buffer.resize(len, zero);
        buffer
    }

    /// Returns `buffer` to the pool, dropping the smallest pooled buffers while the pool holds
    /// more than its bound; a buffer larger than the bound on its own is dropped instead.
    pub fn give(&self, buffer: Vec<T>) {
        put_bounded(
            &mut self.buffers.lock().unwrap_or_else(PoisonError::into_inner),
            buffer,
            self.bound_bytes,
        );
    }
}

/// The smallest buffer of `pool` with room for `len` values, taken out of it; an empty one if
/// none has.
fn take_fitting<T>(pool: &mut Vec<Vec<T>>, len: usize) -> Vec<T> {
    let fits = pool.iter().enumerate().filter(|(_, b)| b.capacity() >= len);
    let smallest = fits.min_by_key(|(_, b)| b.capacity()).map(|(i, _)| i);
    smallest.map(|i| pool.swap_remove(i)).unwrap_or_default()
}

/// Adds `buffer` to `pool`, then drops the smallest buffers while `pool` holds more than
/// `bound` bytes; a buffer larger than `bound` on its own is dropped instead.
fn put_bounded<T>(pool: &mut Vec<Vec<T>>, buffer: Vec<T>, bound: usize) {
    let bytes = |b: &Vec<T>| b.capacity() * size_of::<T>();
    if bytes(&buffer) > bound {
        return;
    }
    pool.push(buffer);
    while pool.iter().map(bytes).sum::<usize>() > bound {
        let Some(smallest) = pool.iter().enumerate().min_by_key(|(_, b)| b.capacity()).map(|(i, _)| i) else {
            break;
        };
        drop(pool.swap_remove(smallest));
    }
}

#[cfg(test)]
mod tests {
    use super::{BufferPool, put_bounded, take_fitting};

    /// A request takes the smallest pooled buffer that holds it, never one it would have to
    /// grow, and a pool over its bound keeps its largest buffers.
    #[test]
    fn the_pool_hands_out_the_smallest_fit_and_keeps_the_largest() {
        let mut pool: Vec<Vec<f64>> = [10, 40, 20].iter().map(|&n| Vec::with_capacity(n)).collect();
        assert_eq!(take_fitting(&mut pool, 15).capacity(), 20);
        assert_eq!(take_fitting(&mut pool, 50).capacity(), 0, "none fits: a fresh one");
        assert_eq!(pool.len(), 2);
        // 10 + 40 + 30 values over a bound of 75: the smallest (10) goes.
        put_bounded(&mut pool, Vec::with_capacity(30), 75 * size_of::<f64>());
        let mut kept: Vec<usize> = pool.iter().map(Vec::capacity).collect();
        kept.sort_unstable();
        assert_eq!(kept, [30, 40]);
        // One buffer larger than the whole bound is not kept, and evicts nothing.
        put_bounded(&mut pool, Vec::with_capacity(100), 75 * size_of::<f64>());
        let mut kept: Vec<usize> = pool.iter().map(Vec::capacity).collect();
        kept.sort_unstable();
        assert_eq!(kept, [30, 40]);
    }

    /// `take_any` hands back a pooled buffer's content, or a fresh zeroed one.
    #[test]
    fn take_any_keeps_what_a_pooled_buffer_held() {
        let pool = BufferPool::<f64>::new(1 << 20);
        pool.give(vec![7.0; 8]);
        assert_eq!(pool.take_any(5, 0.0), [7.0; 5]);
        assert_eq!(pool.take_any(3, 0.0), [0.0; 3], "an empty pool: a fresh, zeroed buffer");
    }
}
