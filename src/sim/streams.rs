//! Every random stream's tag, in one table (docs/MODEL.md §8 lists the same). A stream's
//! seeds are derive_seed(parent, [tag, …]); a tag is its name's ASCII read as a big-endian
//! number, so that distinct names give distinct paths and a seed path reads as what it is.

/// The tag of the stream called `name` (at most 8 ASCII bytes): its bytes as a big-endian
/// number, "trials" being 0x747269616C73.
pub const fn tag(name: &str) -> u64 {
    let bytes = name.as_bytes();
    assert!(bytes.len() <= 8, "a stream's name is at most 8 bytes");
    let mut value = 0u64;
    let mut i = 0;
    while i < bytes.len() {
        value = (value << 8) | bytes[i] as u64;
        i += 1;
    }
    value
}

/// Trial t of individual i in generation g: derive_seed(master, [TRIALS, g, i, t]).
pub const TRIALS: u64 = tag("trials");
/// Initial genomes, selection and variation: one generator, derive_seed(master, [OPERATOR]).
pub const OPERATOR: u64 = tag("operator");
/// Re-evaluation r of the individual whose first trial seed is s₀: [RESAMPLE, s₀, r, t].
pub const RESAMPLE: u64 = tag("resample");
/// A trial's environment under randomised training or QED: derive_seed(trial seed, [ENVIRON]).
pub const ENVIRON: u64 = tag("environ");
/// The order of generation g's common environments, block b: [COMMON_ENVIRONMENTS, g, b].
pub const COMMON_ENVIRONMENTS: u64 = tag("commonen");
/// Candidate trial seeds drawing a common environment: [COMMON_TRIALS, g, i, t, j].
pub const COMMON_TRIALS: u64 = tag("commontr");
/// Candidate re-evaluation seeds drawing a common environment: [COMMON_RESAMPLES, s₀, r, t, j].
pub const COMMON_RESAMPLES: u64 = tag("commonrs");
/// Change k's draws in a perturbed trial: derive_seed(trial seed, [PERTURB, k]).
pub const PERTURB: u64 = tag("perturb");
/// The corrected metrics' fresh trials: [CORRECTED, t].
pub const CORRECTED: u64 = tag("correctd");
/// The grid rule's selection trials for a champion: [CHAMPION, environment, j].
pub const CHAMPION: u64 = tag("champion");
/// Robustness' test trials: [TEST_TRIALS, t].
pub const TEST_TRIALS: u64 = tag("testtri");
/// A recovery search's trials: [SEARCH, h(experiment), run, h(perturbation), k, t].
pub const SEARCH: u64 = tag("searchh");
/// A race's trials: [RACING, h(experiment), run, h(perturbation), round, j].
pub const RACING: u64 = tag("racingtr");
/// The oracle's selection trials: [ORACLE, t].
pub const ORACLE: u64 = tag("oraclese");
/// `sheepdog evaluate --random`'s genome: derive_seed(seed, [GENOME]).
pub const GENOME: u64 = tag("genome");
/// The benchmarks' controller: derive_seed(1, [BENCH]).
pub const BENCH: u64 = tag("bench");
/// The workbench's fresh trials for the swarm it shows: derive_seed(SHOW, [n]).
pub const SHOW: u64 = tag("show");

/// Every stream, by name: what docs/MODEL.md §8's table lists.
pub const ALL: [(&str, u64); 17] = [
    ("trials", TRIALS),
    ("operator", OPERATOR),
    ("resample", RESAMPLE),
    ("environ", ENVIRON),
    ("commonen", COMMON_ENVIRONMENTS),
    ("commontr", COMMON_TRIALS),
    ("commonrs", COMMON_RESAMPLES),
    ("perturb", PERTURB),
    ("correctd", CORRECTED),
    ("champion", CHAMPION),
    ("testtri", TEST_TRIALS),
    ("searchh", SEARCH),
    ("racingtr", RACING),
    ("oraclese", ORACLE),
    ("genome", GENOME),
    ("bench", BENCH),
    ("show", SHOW),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tag_is_its_name_in_ascii_and_every_tag_is_distinct() {
        // The values the streams had when each was written as a literal.
        assert_eq!(TRIALS, 0x7472_6961_6c73);
        assert_eq!(OPERATOR, 0x6f70_6572_6174_6f72);
        assert_eq!(ENVIRON, 0x0065_6e76_6972_6f6e);
        assert_eq!(TEST_TRIALS, 0x0074_6573_7474_7269);
        assert_eq!(SHOW, 0x7368_6f77);
        for (name, value) in ALL {
            assert_eq!(tag(name), value, "{name}");
            let bytes = value.to_be_bytes();
            let ascii: Vec<u8> = bytes.iter().copied().skip_while(|&b| b == 0).collect();
            assert_eq!(ascii, name.as_bytes(), "{name}'s tag spells it");
        }
        let mut values: Vec<u64> = ALL.iter().map(|&(_, v)| v).collect();
        values.sort_unstable();
        values.dedup();
        assert_eq!(values.len(), ALL.len(), "no two streams share a tag");
    }

    #[test]
    fn the_specification_lists_every_stream_with_its_tag() {
        let model = include_str!("../../docs/MODEL.md");
        let rows: Vec<&str> = model
            .lines()
            .filter(|l| l.starts_with("| `") && l.contains("| derive_seed("))
            .collect();
        assert_eq!(
            rows.len(),
            ALL.len(),
            "docs/MODEL.md §8 has a row per stream: {rows:#?}"
        );
        for (name, value) in ALL {
            let row = format!("| `{name}` | {value:#X} |").replace("0X", "0x");
            assert!(
                rows.iter().any(|r| r.starts_with(&row)),
                "docs/MODEL.md §8 lists {row}"
            );
        }
    }
}
