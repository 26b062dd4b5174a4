//! The reader's unit tests: the line cap and the trimming of fields.

use super::*;

mod line_cap_tests {
    use super::*;
    use proptest::prelude::*;

    /// The definition: fails as soon as a run of bytes without a newline passes the cap.
    fn fails_per_byte(text: &[u8]) -> bool {
        let mut run = 0usize;
        text.iter().any(|&b| {
            run = if b == b'\n' { 0 } else { run + 1 };
            run > MAX_LINE_BYTES
        })
    }

    /// `text` fed to [`LineCapped::account`] in chunks of the given sizes (cycled).
    fn fails_chunked(text: &[u8], sizes: &[usize]) -> bool {
        let mut cap = LineCapped::new(());
        let mut rest = text;
        for &size in sizes.iter().cycle() {
            if rest.is_empty() {
                return false;
            }
            let (chunk, tail) = rest.split_at(size.clamp(1, rest.len()));
            if cap.account(chunk).is_err() {
                return true;
            }
            rest = tail;
        }
        unreachable!("the sizes cycle until the text is consumed")
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        #[test]
        fn chunked_accounting_matches_the_per_byte_definition(
            lines in prop::collection::vec(prop_oneof![0usize..600, (MAX_LINE_BYTES - 2)..(MAX_LINE_BYTES + 3)], 1..4),
            sizes in prop::collection::vec(prop_oneof![1usize..9000, (MAX_LINE_BYTES - 1)..(MAX_LINE_BYTES + 2)], 1..4),
        ) {
            let mut text = Vec::new();
            for (k, len) in lines.iter().enumerate() {
                text.extend(std::iter::repeat_n(b'1', *len));
                if k + 1 < lines.len() {
                    text.push(b'\n');
                }
            }
            prop_assert_eq!(fails_chunked(&text, &sizes), fails_per_byte(&text));
        }
    }

    #[test]
    fn an_endless_line_is_refused() {
        let zeros = std::io::repeat(0u8);
        let mut r = LineCapped::new(zeros);
        let mut buf = vec![0u8; 8192];
        let reads = (0..=MAX_LINE_BYTES / 8192 + 1).map(|_| r.read(&mut buf)).position(|x| x.is_err());
        assert_eq!(reads, Some(MAX_LINE_BYTES / 8192), "refused on the read that passes the cap");
    }
}

mod trimming_tests {
    use super::*;

    /// Every pose of `text` (one link, no obstacles).
    fn poses(text: &str) -> Vec<(u64, Real, Vec2, Real, Vec<Real>)> {
        let mut r = SampleReader::new(text.as_bytes(), 1, 0, &ReadOptions::default()).unwrap();
        let mut out = Vec::new();
        while let Some(s) = r.next_sample().unwrap() {
            out.push((s.line, s.t, s.base, s.phi, s.q.clone()));
        }
        out
    }

    #[test]
    fn padded_quoted_and_crlf_fields_read_like_plain_ones() {
        let plain = "t,base_x,base_y,base_angle,q1\n0,1.5,2,0.1,0.2\n0.01,1.5,2,0.1,0.25\n";
        let padded = "\u{feff}\" t \", base_x ,\tbase_y,\"base_angle\" ,q1 \r\n 0 ,\" 1.5 \",2\t,0.1, 0.2\r\n\r\n0.01 ,1.5,2,0.1,0.25\r\n";
        let (a, b) = (poses(plain), poses(padded));
        assert_eq!(a.len(), 2);
        // Same values; the padded file's second row is on line 4 (a blank line before it).
        assert_eq!(
            a.iter().map(|p| (p.1, p.2, p.3, p.4.clone())).collect::<Vec<_>>(),
            b.iter().map(|p| (p.1, p.2, p.3, p.4.clone())).collect::<Vec<_>>()
        );
        assert_eq!(b.iter().map(|p| p.0).collect::<Vec<_>>(), [2, 4]);
    }

    #[test]
    fn inner_spaces_are_still_refused() {
        let text = "t,base_x,base_y,base_angle,q1\n0,1 5,2,0.1,0.2\n";
        let mut r = SampleReader::new(text.as_bytes(), 1, 0, &ReadOptions::default()).unwrap();
        let e = r.next_sample().unwrap_err().to_string();
        assert!(e.contains("base_x") && e.contains("1 5"), "{e}");
    }
}
