//! Numbers as the exported files write them: the shortest decimal that reads back as the
//! same f64 (Rust's `Display`), so an engine parses exactly the scenario's value.

use space_robot::math::Real;

/// One number, round-tripping exactly. Finite inputs only (the scenario check sees to it).
pub(crate) fn num(x: Real) -> String {
    // `-0` would read back as 0.0 but looks like a sign error in a file.
    // Exponent form for the very small and very large (Rust's `{:e}` is shortest round-trip
    // too), so that 2.4e-17 is not written with sixteen leading zeros.
    if x == 0.0 {
        "0".into()
    } else if x.abs() < 1e-5 || x.abs() >= 1e16 {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Numbers separated by single spaces, as MJCF and URDF vectors are written.
pub(crate) fn list(values: impl IntoIterator<Item = Real>) -> String {
    values.into_iter().map(num).collect::<Vec<_>>().join(" ")
}
