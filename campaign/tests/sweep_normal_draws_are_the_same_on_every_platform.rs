//! Guards that a case's normal draws (and so its values and id) do not depend on the
//! platform's maths library: they are Box–Muller with `libm`'s logarithm, square root and
//! cosine, which are the same code everywhere (the platform's `ln` and `cos` differ from it
//! in the last bit for some inputs, e.g. glibc's for about one draw in fifteen).

use campaign::{SplitMix64, SweepFile, as_number, case};

#[test]
fn normal_draws_are_libms_box_muller_bit_for_bit() {
    let (mean, sd, n) = (3000.0, 300.0, 5000);
    let text = format!("name='t'\nbase='paper'\nseed=2026\nsamples={n}\n[[vary]]\nkey='tip_pid.kp'\nnormal={{mean={mean},sd={sd}}}\n");
    let file = SweepFile::from_toml_str(&text).unwrap();
    let spreads = file.validate().unwrap();
    for index in 0..n {
        let mut rng = SplitMix64::for_draw(2026, 0, index as u64);
        let (u1, u2) = (1.0 - rng.next_f64(), rng.next_f64());
        let expected = mean + sd * (libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2));
        let got = as_number(&case(&file, &spreads, index).values[0].1).unwrap();
        assert_eq!(got.to_bits(), expected.to_bits(), "case {index}: {got} vs libm's {expected}");
    }
}
