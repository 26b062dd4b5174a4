//! Numbers as people read them in captions, tables and legends.

use space_robot::math::Real;

/// A number in plain decimal when ordinary, scientific otherwise, without trailing zeros:
/// `0.1`, `1e-6` (tested below).
pub fn fmt_num(x: Real) -> String {
    if x == 0.0 || (x.abs() >= 1e-3 && x.abs() < 1e5) {
        let s = format!("{x:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{x:e}")
    }
}

/// A length in m, cm, mm or µm, whichever reads best, e.g. `1 mm`.
pub fn fmt_length(m: Real) -> String {
    let a = m.abs();
    if a >= 1.0 || a == 0.0 {
        format!("{} m", fmt_num(m))
    } else if a >= 1e-2 {
        format!("{} cm", fmt_num(m * 1e2))
    } else if a >= 1e-3 {
        format!("{} mm", fmt_num(m * 1e3))
    } else if a >= 1e-6 {
        format!("{} µm", fmt_num(m * 1e6))
    } else {
        format!("{m:e} m")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_lengths_read_plainly() {
        assert_eq!(fmt_num(0.1), "0.1");
        assert_eq!(fmt_num(1e-6), "1e-6");
        assert_eq!(fmt_num(0.001), "0.001");
        assert_eq!(fmt_length(1e-3), "1 mm");
        assert_eq!(fmt_length(0.01), "1 cm");
        assert_eq!(fmt_length(2.5e-4), "250 µm");
        assert_eq!(fmt_length(0.85), "85 cm");
    }
}
