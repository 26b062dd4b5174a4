//! The cases of a sweep: the product of every listed or gridded key, times `samples` seeded
//! draws of every key with a distribution. A case's draws depend only on the seed, the
//! key's position and the case's index, so any slice of the cases is the same wherever and
//! in whatever order it is generated.
//!
//! ```
//! use campaign::SplitMix64;
//! let mut r = SplitMix64::new(1234567);
//! assert_eq!(r.next_u64(), 6457827717110365317);
//! ```

use crate::file::{Spread, SweepFile};

/// Vigna's SplitMix64: a small, fast, exactly reproducible generator.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform draw in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A generator for one (seed, stream, index) triple, independent of every other.
    pub fn for_draw(seed: u64, stream: u64, index: u64) -> Self {
        let mut a = Self::new(seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03));
        let mixed = a.next_u64() ^ index.wrapping_mul(0x8CB9_2BA7_2F3D_8DD7);
        let mut b = Self::new(mixed);
        b.next_u64();
        b
    }
}

/// One case: its index in the sweep, its id and the value of every varied key.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Position in the sweep, from 0.
    pub index: usize,
    /// `<index>-<hash of the values>`, six digits and eight hex digits: the name of its
    /// record file, stable across runs, shards and resumes.
    pub id: String,
    /// (key, value), in the order of the sweep file's `[[vary]]` entries.
    pub values: Vec<(String, toml::Value)>,
}

/// A value as it appears in the summary: numbers in Rust's shortest round-trip form.
pub fn format_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => crate::summary::number(*f),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A value as a number, when it is one.
pub fn as_number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// FNV-1a, 64 bits: the fingerprint of a sweep and the hash in a case id.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3))
}

/// Number of values of a listed or gridded key (1 for a drawn one).
fn size(s: &Spread) -> usize {
    match s {
        Spread::Values(v) => v.len(),
        Spread::Grid(g) => g.steps,
        _ => 1,
    }
}

/// Number of cases of a validated sweep.
pub fn case_count(file: &SweepFile, spreads: &[Spread]) -> usize {
    spreads.iter().map(size).product::<usize>() * file.samples
}

/// Case `index` of a validated sweep (`index < case_count`).
pub fn case(file: &SweepFile, spreads: &[Spread], index: usize) -> Case {
    let samples = file.samples;
    let (mut g, s) = (index / samples, index % samples);
    let mut positions = vec![0usize; spreads.len()];
    for (j, sp) in spreads.iter().enumerate().rev() {
        let n = size(sp);
        positions[j] = g % n;
        g /= n;
    }
    let values: Vec<(String, toml::Value)> = spreads
        .iter()
        .enumerate()
        .map(|(j, sp)| {
            let k = positions[j];
            let v = match sp {
                Spread::Values(v) => v[k].clone(),
                Spread::Grid(gr) => {
                    let x = if gr.steps == 1 { gr.from } else { gr.from + (gr.to - gr.from) * k as f64 / (gr.steps - 1) as f64 };
                    toml::Value::Float(x)
                }
                Spread::Uniform(r) => {
                    let u = SplitMix64::for_draw(file.seed, j as u64, index as u64).next_f64();
                    toml::Value::Float(r.low + (r.high - r.low) * u)
                }
                Spread::Normal(n) => {
                    let mut rng = SplitMix64::for_draw(file.seed, j as u64, index as u64);
                    let (u1, u2) = (1.0 - rng.next_f64(), rng.next_f64());
                    toml::Value::Float(n.mean + n.sd * box_muller(u1, u2))
                }
                Spread::Lhs(r) => {
                    let stratum = lhs_permutation(file.seed, j, samples)[s];
                    let u = SplitMix64::for_draw(file.seed, j as u64, index as u64).next_f64();
                    toml::Value::Float(r.low + (r.high - r.low) * (stratum as f64 + u) / samples as f64)
                }
            };
            (file.vary[j].key.clone(), v)
        })
        .collect();
    let text: String = values.iter().map(|(k, v)| format!("{k}={};", format_value(v))).collect();
    let id = format!("{index:06}-{:08x}", fnv1a(text.as_bytes()) as u32);
    Case { index, id, values }
}

/// A standard normal draw from two uniform ones (Box–Muller; u1 in (0, 1] keeps the
/// logarithm finite). `libm`'s logarithm and cosine, not the platform's, so that a case's
/// values, and its id, are the same on every platform.
pub fn box_muller(u1: f64, u2: f64) -> f64 {
    libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2)
}

/// The stratum of each sample of key `j` (a seeded Fisher–Yates shuffle of 0..samples).
fn lhs_permutation(seed: u64, j: usize, samples: usize) -> Vec<usize> {
    let mut p: Vec<usize> = (0..samples).collect();
    let mut rng = SplitMix64::for_draw(seed, j as u64, u64::MAX);
    for i in (1..samples).rev() {
        let k = (rng.next_u64() % (i as u64 + 1)) as usize;
        p.swap(i, k);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs for seed 1234567 of the reference implementation
    /// (prng.di.unimi.it/splitmix64.c), as published with it.
    #[test]
    fn splitmix_matches_the_reference_sequence() {
        let mut r = SplitMix64::new(1234567);
        let got: Vec<u64> = (0..5).map(|_| r.next_u64()).collect();
        assert_eq!(got, [6457827717110365317, 3203168211198807973, 9817491932198370423, 4593380528125082431, 16408922859458223821]);
    }

    #[test]
    fn latin_hypercube_puts_one_draw_in_every_stratum() {
        let text = "name='t'\nbase='paper'\nsamples=50\n[[vary]]\nkey='tip_pid.kp'\nlhs={low=0.0,high=10.0}\n";
        let f = SweepFile::from_toml_str(text).unwrap();
        let sp = f.validate().unwrap();
        let mut strata: Vec<usize> = (0..50).map(|i| (as_number(&case(&f, &sp, i).values[0].1).unwrap() / 0.2) as usize).collect();
        strata.sort();
        assert_eq!(strata, (0..50).collect::<Vec<_>>());
    }

    #[test]
    fn normal_draws_have_the_asked_mean_and_spread() {
        let text = "name='t'\nbase='paper'\nsamples=20000\n[[vary]]\nkey='tip_pid.kp'\nnormal={mean=3.0,sd=0.5}\n";
        let f = SweepFile::from_toml_str(text).unwrap();
        let sp = f.validate().unwrap();
        let x: Vec<f64> = (0..20000).map(|i| as_number(&case(&f, &sp, i).values[0].1).unwrap()).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        // Standard error of the mean 0.5/√20000 = 0.0035; of the sd about 0.0025: 5 σ bounds.
        assert!((mean - 3.0).abs() < 0.018, "{mean}");
        assert!((sd - 0.5).abs() < 0.013, "{sd}");
    }

    #[test]
    fn grids_form_a_product_first_key_slowest() {
        let text = "name='t'\nbase='paper'\n[[vary]]\nkey='a'\ngrid={from=0.0,to=1.0,steps=3}\n[[vary]]\nkey='b'\nvalues=[10, 20]\n";
        let f = SweepFile::from_toml_str(text).unwrap();
        let sp = f.validate().unwrap();
        assert_eq!(case_count(&f, &sp), 6);
        let v: Vec<String> =
            (0..6).map(|i| case(&f, &sp, i).values.iter().map(|(_, v)| format_value(v)).collect::<Vec<_>>().join(",")).collect();
        assert_eq!(v, ["0,10", "0,20", "0.5,10", "0.5,20", "1,10", "1,20"]);
    }
}
