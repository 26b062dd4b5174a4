//! Allocations whose size the user decides (a polygon's sides, a stage's samples) are
//! reserved whole and fallibly at the start, so that a raised `--limit` the system cannot
//! serve is a runtime failure with a message (exit 3) instead of an abort. What is
//! certified: the reservation itself. What is not: memory that the system promised and
//! cannot deliver later (overcommit), nor the small allocations of libraries.

/// An allocation the system refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{what}: cannot allocate {bytes} bytes ({gib:.1} GiB), more memory than the system gives; lower it (or the --limit that allowed it)", gib = *bytes as f64 / f64::from(1u32 << 30))]
pub struct OutOfMemory {
    /// What it was for, with the key and value that sized it.
    pub what: String,
    /// Bytes asked for.
    pub bytes: u64,
}

/// An empty vector with room for `count` elements, or the [`OutOfMemory`] of `what()`.
///
/// ```
/// let v: Vec<f64> = space_robot::memory::vec_with_capacity(10, || "ten".into()).unwrap();
/// assert!(v.capacity() >= 10);
/// let e = space_robot::memory::vec_with_capacity::<f64>(usize::MAX / 16, || "samples = huge".into()).unwrap_err();
/// assert!(e.to_string().starts_with("samples = huge: cannot allocate"));
/// ```
pub fn vec_with_capacity<T>(count: usize, what: impl FnOnce() -> String) -> Result<Vec<T>, OutOfMemory> {
    let mut v = Vec::new();
    v.try_reserve_exact(count).map_err(|_| OutOfMemory { what: what(), bytes: (count as u64).saturating_mul(size_of::<T>() as u64) })?;
    Ok(v)
}
