//! Floats as CSV text: exactly `f64`'s `Display` (the shortest digits that read back to the
//! same value, never an exponent), written from Żmij's shortest digits without allocating
//! (the `zmij` crate serde_json uses: on the paper stage's CSV its share of the profile is
//! two thirds of Ryū's).
//!
//! Żmij and `Display` both pick, among the shortest digit strings that read back to `v`, the
//! one closest to `v`; they may differ only on an exact tie (`Display` rounds it up, e.g.
//! 2⁻²⁵, where Ryū rounds to even). A tie needs an exact decimal expansion of at most 18 significant digits,
//! which a cheap test on the bits finds; those rare values go through `Display` itself.
//!
//! ```
//! let mut s = String::new();
//! for v in [0.1, -2.5e-7, 1e21, 3.0, -0.0] {
//!     space_robot::float_text::push_display(&mut s, v);
//!     s.push(' ');
//! }
//! assert_eq!(s, format!("{} {} {} {} {} ", 0.1, -2.5e-7, 1e21, 3.0, -0.0));
//! ```

use crate::math::Real;

/// Appends `v` to `out` as `v.to_string()` would; `v` must be finite.
pub fn push_display(out: &mut String, v: Real) {
    debug_assert!(v.is_finite());
    if v == 0.0 {
        out.push_str(if v.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    if may_tie(v) {
        use std::fmt::Write as _;
        let _ = write!(out, "{v}");
        return;
    }
    let mut buf = zmij::Buffer::new();
    let text = buf.format_finite(v);
    // Without an exponent Żmij already writes `Display`'s digits, but for an integer's ".0".
    // It writes none from 1e-5 to 1e16; the range test spares a search of the text, and
    // outside it the exponent is found from the end (at most 5 bytes: "e-308").
    let bytes = text.as_bytes();
    let e_at = if (1e-4..1e15).contains(&v.abs()) { None } else { bytes.iter().rposition(|&b| b == b'e') };
    let Some(e_at) = e_at else {
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    };
    let (mantissa, exp) = (&text[..e_at], &text[e_at + 1..]);
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(rest) => ("-", rest),
        None => ("", mantissa),
    };
    let exp = exp.parse::<i32>().expect("Żmij writes a decimal exponent");
    // The digits without the point, and the point's place in them: value = 0.d1d2… × 10^point.
    let dot = mantissa.bytes().position(|b| b == b'.');
    let (int, frac) = dot.map_or((mantissa, ""), |d| (&mantissa[..d], &mantissa[d + 1..]));
    let mut digits = [0u8; 40];
    let mut len = 0;
    for &b in int.as_bytes().iter().chain(frac.as_bytes()) {
        digits[len] = b;
        len += 1;
    }
    let mut point = int.len() as i32 + exp;
    // Leading zeros (0.001) move the point; trailing zeros (1.0, 120) are the point's business.
    let lead = digits[..len].iter().take_while(|&&b| b == b'0').count();
    point -= lead as i32;
    let digits = &digits[lead..len];
    let digits = &digits[..digits.iter().rposition(|&b| b != b'0').map_or(0, |i| i + 1)];
    out.push_str(sign);
    let k = digits.len() as i32;
    if point <= 0 {
        out.push_str("0.");
        push_zeros(out, -point);
        out.push_str(ascii(digits));
    } else if point < k {
        out.push_str(ascii(&digits[..point as usize]));
        out.push('.');
        out.push_str(ascii(&digits[point as usize..]));
    } else {
        out.push_str(ascii(digits));
        push_zeros(out, point - k);
    }
}

/// Appends `n` zeros.
fn push_zeros(out: &mut String, n: i32) {
    const ZEROS: &str = "0000000000000000000000000000000000000000000000000000000000000000";
    let mut n = n.max(0) as usize;
    while n > 0 {
        let k = n.min(ZEROS.len());
        out.push_str(&ZEROS[..k]);
        n -= k;
    }
}

/// Digits as text.
fn ascii(digits: &[u8]) -> &str {
    std::str::from_utf8(digits).expect("ASCII digits")
}

/// Whether `v`'s exact decimal expansion has at most 18 significant digits (or `v` is an
/// integer of 2⁵³ or more), the only values whose shortest digits can be an exact tie.
fn may_tie(v: Real) -> bool {
    let bits = v.to_bits();
    let (biased, frac) = ((bits >> 52) & 0x7ff, bits & ((1 << 52) - 1));
    let (m, e) = if biased == 0 { (frac, -1074) } else { (frac | (1 << 52), biased as i64 - 1075) };
    let tz = m.trailing_zeros();
    let (m, e) = (m >> tz, e + tz as i64);
    if e >= 0 {
        // An integer below 2⁵³ prints exactly: no shorter string is within half a unit.
        return e + (64 - m.leading_zeros() as i64) > 53;
    }
    // m · 2^e = m · 5^(−e) · 10^e with m odd: its significant digits are those of m · 5^(−e).
    -e <= 27 && (m as u128) * 5u128.pow((-e) as u32) < 1_000_000_000_000_000_000
}
