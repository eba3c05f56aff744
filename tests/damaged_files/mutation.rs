//! Seeded mutations of a file's bytes, and what each implies about the file.

use sheepdog::sim::rng::Rng;

/// The seed the mutations are drawn from: `SHEEPDOG_FUZZ_SEED`, or 1.
pub fn fuzz_seed() -> u64 {
    std::env::var("SHEEPDOG_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

/// What a mutation did, and what it implies about the file.
pub struct Mutation {
    pub text: Vec<u8>,
    pub what: String,
    /// The mutation cannot leave the file valid.
    pub breaks: bool,
}

/// Positions of the numbers in `text`: (start, end). Digits inside a quoted string are
/// part of a name ("slow-dogs-0.5"), not a number.
pub fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut found = Vec::new();
    let mut k = 0;
    let mut in_string = false;
    while k < text.len() {
        if in_string {
            match text[k] {
                b'\\' => k += 1,
                b'"' => in_string = false,
                _ => {}
            }
            k += 1;
            continue;
        }
        if text[k] == b'"' {
            in_string = true;
            k += 1;
            continue;
        }
        let starts = text[k].is_ascii_digit()
            || (text[k] == b'-' && text.get(k + 1).is_some_and(u8::is_ascii_digit));
        let after_word = k > 0 && (text[k - 1].is_ascii_alphanumeric() || text[k - 1] == b'_');
        if starts && !after_word {
            let start = k;
            k += 1;
            while k < text.len()
                && (text[k].is_ascii_digit() || matches!(text[k], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                k += 1;
            }
            found.push((start, k));
        } else {
            k += 1;
        }
    }
    found
}

/// The lines of `text` that hold one whole `name: value,` field (RON) or one row (CSV).
fn field_lines(text: &[u8], csv: bool) -> Vec<(usize, usize)> {
    let mut lines = Vec::new();
    let mut start = 0;
    for (k, &b) in text.iter().enumerate() {
        if b == b'\n' {
            let line = std::str::from_utf8(&text[start..k]).unwrap_or("").trim();
            let whole = if csv {
                start > 0 && !line.is_empty()
            } else {
                let named = line
                    .split_once(':')
                    .is_some_and(|(n, _)| n.chars().all(|c| c.is_alphanumeric() || c == '_'));
                named && line.ends_with(',') && !line.ends_with("(,") && balanced(line)
            };
            if whole {
                lines.push((start, k + 1));
            }
            start = k + 1;
        }
    }
    lines
}

fn balanced(line: &str) -> bool {
    let opens = line.matches(['(', '[']).count();
    let closes = line.matches([')', ']']).count();
    opens == closes
}

fn splice(text: &[u8], (a, b): (usize, usize), with: &[u8]) -> Vec<u8> {
    [&text[..a], with, &text[b..]].concat()
}

fn pick<T: Copy>(rng: &mut Rng, items: &[T]) -> Option<T> {
    (!items.is_empty()).then(|| items[rng.below(items.len() as u64) as usize])
}

/// One seeded mutation of `text`.
pub fn mutate(rng: &mut Rng, text: &[u8], csv: bool) -> Mutation {
    let nums = numbers(text);
    loop {
        let m = match rng.below(8) {
            0 => {
                let at = rng.below(text.len() as u64) as usize;
                // Cutting off nothing but white space leaves the same file.
                let breaks = text[at..].iter().any(|b| !b.is_ascii_whitespace()) && !csv;
                Some(Mutation {
                    text: text[..at].to_vec(),
                    what: format!("truncated to {at} bytes"),
                    breaks,
                })
            }
            1 => {
                let at = rng.below(text.len() as u64) as usize;
                let bit = 1u8 << rng.below(8);
                let mut t = text.to_vec();
                t[at] ^= bit;
                Some(Mutation {
                    text: t,
                    what: format!("byte {at} flipped by {bit:#04x}"),
                    breaks: false,
                })
            }
            2 => pick(rng, &nums).map(|n| {
                let with = pick(rng, &["NaN", "inf", "-inf"]).unwrap();
                Mutation {
                    text: splice(text, n, with.as_bytes()),
                    what: format!("number at byte {} made {with}", n.0),
                    breaks: true,
                }
            }),
            3 => pick(rng, &nums).map(|n| Mutation {
                text: splice(text, (n.0, n.0), b"-"),
                what: format!("number at byte {} negated", n.0),
                breaks: false,
            }),
            4 => pick(rng, &nums).map(|n| {
                let with = pick(
                    rng,
                    &["1e300", "4294967296", "18446744073709551616", "99999"],
                )
                .unwrap();
                Mutation {
                    text: splice(text, n, with.as_bytes()),
                    what: format!("number at byte {} made {with}", n.0),
                    breaks: false,
                }
            }),
            5 => pick(rng, &field_lines(text, csv)).map(|l| Mutation {
                text: splice(text, l, b""),
                what: format!("line at byte {} removed", l.0),
                // A missing RON field fails to parse, unless it has a default (those are
                // caught by reading the value back unchanged, or by what they default to).
                breaks: !csv,
            }),
            6 => pick(rng, &field_lines(text, csv)).map(|l| Mutation {
                text: splice(text, (l.1, l.1), &text[l.0..l.1]),
                what: format!("line at byte {} written twice", l.0),
                breaks: true,
            }),
            _ => {
                // Shorten a list: drop its last item.
                let closes: Vec<usize> = (0..text.len()).filter(|&k| text[k] == b']').collect();
                pick(rng, &closes).and_then(|close| {
                    let comma = text[..close].iter().rposition(|&b| b == b',')?;
                    let open = text[..close].iter().rposition(|&b| b == b'[')?;
                    (comma > open).then(|| Mutation {
                        text: splice(text, (comma, close), b""),
                        what: format!("last item of the list ending at byte {close} dropped"),
                        breaks: false,
                    })
                })
            }
        };
        if let Some(m) = m
            && m.text != text
        {
            return m;
        }
    }
}
