//! Text made of rows in parts, in row order: chunks of rows formatted on the rayon pool, a
//! few at a time with their buffers reused, each handed on as soon as it and every chunk
//! before it are ready. The writer of a trajectory CSV writes while the pool formats, and
//! the text never lies in memory whole (the paper stage's 3 MB CSV: 1,960 page faults of the
//! process before, 1,430 after).

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::mpsc;

/// Rows per formatting task.
const ROWS_PER_TASK: usize = 512;

/// Chunks formatted or waiting to be written, per pool thread.
const IN_FLIGHT_PER_THREAD: usize = 2;

/// Hands `sink` the text `format` makes of each chunk of `rows`, in row order; stops at the
/// first error, `format`'s or `sink`'s. On the pool when called from outside it (the calling
/// thread writes while the pool formats); inside it (a run in a parallel caller) or on a
/// one-thread pool, chunk after chunk in one reused buffer.
pub(super) fn for_each_part<T: Sync, E: Send>(
    rows: &[T],
    format: &(dyn Fn(&[T], &mut String) -> Result<(), E> + Sync),
    bytes_per_row: usize,
    sink: &mut dyn FnMut(&[u8]) -> Result<(), E>,
) -> Result<(), E> {
    let chunks: Vec<&[T]> = rows.chunks(ROWS_PER_TASK).collect();
    let capacity = ROWS_PER_TASK.min(rows.len()) * bytes_per_row;
    if chunks.len() < 2 || rayon::current_thread_index().is_some() || rayon::current_num_threads() < 2 {
        let mut buf = String::with_capacity(capacity);
        for rows in chunks {
            buf.clear();
            format(rows, &mut buf)?;
            sink(buf.as_bytes())?;
        }
        return Ok(());
    }
    let in_flight = IN_FLIGHT_PER_THREAD * rayon::current_num_threads();
    rayon::in_place_scope(|scope| {
        let (done, finished) = mpsc::channel();
        let spawn = |i: usize, mut buf: String| {
            let (done, rows) = (done.clone(), chunks[i]);
            scope.spawn(move |_| {
                buf.clear();
                let result = catch_unwind(AssertUnwindSafe(|| format(rows, &mut buf)));
                let _ = done.send((i, buf, result)); // the receiver is gone only after an error
            });
        };
        let mut spawned = chunks.len().min(in_flight);
        (0..spawned).for_each(|i| spawn(i, String::with_capacity(capacity)));
        let mut ready = BTreeMap::new();
        let mut written = 0;
        while written < chunks.len() {
            let Ok((i, buf, result)) = finished.recv() else { break };
            ready.insert(i, (buf, result));
            while let Some((buf, result)) = ready.remove(&written) {
                result.unwrap_or_else(|panic| resume_unwind(panic))?;
                sink(buf.as_bytes())?;
                written += 1;
                if spawned < chunks.len() {
                    spawn(spawned, buf);
                    spawned += 1;
                }
            }
        }
        Ok(())
    })
}
