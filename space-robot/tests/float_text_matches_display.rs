//! The trajectory CSV must stay byte-identical to `f64`'s `Display` (the paper's files and
//! every reader's expectations): the fast formatter is checked against it on random bit
//! patterns, every binade and the awkward cases.

use proptest::prelude::*;
use space_robot::float_text::push_display;

fn check(v: f64) {
    let mut s = String::new();
    push_display(&mut s, v);
    assert_eq!(s, v.to_string(), "bits {:#018x}", v.to_bits());
    assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "round trip of {s}");
}

#[test]
fn every_binade_and_the_edge_cases_print_as_display() {
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.1,
        0.3,
        1e21,
        1e22,
        1e-7,
        123456789012345680.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        9007199254740993.0,
        0.30000000000000004,
        2.5e-7,
        1.5e16,
        100.0,
        1e15,
        1e16,
        1e17,
    ];
    for v in specials {
        check(v);
    }
    // Every binade, a few mantissas each, both signs; powers of ten and their neighbours.
    for e in 0..2047u64 {
        for m in [0u64, 1, 0x8_0000_0000_0000, 0xF_FFFF_FFFF_FFFF, 0x1234_5678_9ABC] {
            let v = f64::from_bits((e << 52) | m);
            check(v);
            check(-v);
        }
    }
    for p in -320..=308 {
        let v: f64 = format!("1e{p}").parse().unwrap();
        check(v);
        check(f64::from_bits(v.to_bits() + 1));
        check(f64::from_bits(v.to_bits() - 1));
    }
    for i in 0..100_000 {
        check(i as f64 * 0.01);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200_000))]
    #[test]
    fn random_bit_patterns_print_as_display(bits in any::<u64>()) {
        let v = f64::from_bits(bits);
        prop_assume!(v.is_finite());
        check(v);
    }
}
