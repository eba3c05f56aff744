//! Damaged run files, fuzzed: real run directories are written once, then every kind of
//! file a run holds (and a genome file) is damaged many times over, by seeded mutations,
//! and fed to the command that reads it.
//!
//! A command passes when it either refuses the file (a non-zero exit, no panic, an error
//! naming the file, and nothing changed on disk) or accepts a file that is still valid.
//! A file is known to be invalid when the mutation cannot leave it valid (a truncation, a
//! number made NaN or infinite, a field removed or written twice); it is known to be
//! unchanged when it reads back as the same value, and then the command must give the
//! same result as on the original. Every command is bounded in time.
//!
//! The mutations are drawn from `SHEEPDOG_FUZZ_SEED` (default 1), which the test prints;
//! with `SHEEPDOG_FUZZ_VERBOSE` set, every case says what it did and what the command said.

mod common;

use common::{output_within, printed, sheepdog, snapshot};
use sheepdog::evo::{Archive, Individual};
use sheepdog::experiment::RunDir;
use sheepdog::experiment::run::checkpoint::Checkpoint;
use sheepdog::experiment::run::metrics::MetricsRecord;
use sheepdog::experiment::{Experiment, RunStatus};
use sheepdog::sim::rng::Rng;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Duration;

/// Mutations per kind of file.
const CASES: usize = 60;
/// How long one command may take on a damaged file.
const LIMIT: Duration = Duration::from_secs(180);

fn fuzz_seed() -> u64 {
    std::env::var("SHEEPDOG_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

/// The run directories every case starts from, written once.
struct Runs {
    _tmp: tempfile::TempDir,
    /// MAP-Elites, heterogeneous: finished, and the same run stopped one generation early.
    mhet: PathBuf,
    mhet_stopped: PathBuf,
    /// SSGA, homogeneous, finished: the source of the reference archive.
    shom: PathBuf,
    /// An allocation run (ASHET) on that reference archive, stopped one generation early.
    ashet_stopped: PathBuf,
    reference: PathBuf,
}

fn must(args: &[&str]) {
    let out = output_within(sheepdog().args(args), Duration::from_secs(600));
    assert!(out.status.success(), "{args:?}:\n{}", printed(&out));
}

fn evolve(algorithm: &str, out: &Path, extra: &[&str]) {
    let out = out.to_str().unwrap();
    let mut args = vec![
        "evolve",
        "--scene",
        "scenes/easy.ron",
        "--algorithm",
        algorithm,
        "--population",
        "6",
        "--generations",
        "3",
        "--seed",
        "5",
        "--quiet",
        "--out",
        out,
    ];
    args.extend(extra);
    must(&args);
}

fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let at = |name: &str| tmp.path().join(name);
        evolve("mhet", &at("mhet"), &[]);
        evolve("mhet", &at("mhet-stopped"), &["--stop-after", "2"]);
        evolve("shom", &at("shom"), &[]);
        let reference = at("reference.ron");
        must(&[
            "reference",
            "--out",
            reference.to_str().unwrap(),
            at("shom").to_str().unwrap(),
        ]);
        let r = reference.to_str().unwrap().to_string();
        evolve(
            "ashet",
            &at("ashet-stopped"),
            &["--reference", &r, "--stop-after", "2"],
        );
        eprintln!(
            "fuzz seed: {} (set SHEEPDOG_FUZZ_SEED to draw other mutations)",
            fuzz_seed()
        );
        Runs {
            mhet: at("mhet"),
            mhet_stopped: at("mhet-stopped"),
            shom: at("shom"),
            ashet_stopped: at("ashet-stopped"),
            reference,
            _tmp: tmp,
        }
    })
}

/// What a mutation did, and what it implies about the file.
struct Mutation {
    text: Vec<u8>,
    what: String,
    /// The mutation cannot leave the file valid.
    breaks: bool,
}

/// Positions of the numbers in `text`: (start, end).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut found = Vec::new();
    let mut k = 0;
    while k < text.len() {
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
fn mutate(rng: &mut Rng, text: &[u8], csv: bool) -> Mutation {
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

/// Whether two versions of a file read as the same value (without any checks).
fn same_value(kind: Kind, a: &[u8], b: &[u8]) -> bool {
    fn ron_eq<T: serde::de::DeserializeOwned + PartialEq>(a: &[u8], b: &[u8]) -> bool {
        let read = |t: &[u8]| -> Option<T> { ron::from_str(std::str::from_utf8(t).ok()?).ok() };
        matches!((read(a), read(b)), (Some(x), Some(y)) if x == y)
    }
    match kind {
        Kind::Checkpoint => ron_eq::<Checkpoint>(a, b),
        Kind::Experiment => ron_eq::<Experiment>(a, b),
        Kind::Archive | Kind::Reference => ron_eq::<Archive>(a, b),
        Kind::Population => ron_eq::<Vec<Individual>>(a, b),
        Kind::Genome => ron_eq::<Vec<f64>>(a, b),
        Kind::Metrics => {
            // The header is part of the value: a column renamed is not the same file.
            let read = |t: &[u8]| -> Option<(csv::StringRecord, Vec<MetricsRecord>)> {
                let mut reader = csv::Reader::from_reader(t);
                let header = reader.headers().ok()?.clone();
                let rows = reader.deserialize().collect::<Result<_, _>>().ok()?;
                Some((header, rows))
            };
            matches!((read(a), read(b)), (Some(x), Some(y)) if x == y)
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Checkpoint,
    Metrics,
    Experiment,
    Archive,
    Population,
    Reference,
    Genome,
}

/// A command to feed a damaged file to: where the file goes, and how the result is judged.
struct Target {
    /// The run directory copied for the case (None: the file stands alone).
    run: Option<PathBuf>,
    /// The file damaged, inside the copy (or alone).
    file: &'static str,
    /// The intact file.
    original: PathBuf,
    /// The command's arguments; `{dir}` is the copy, `{file}` the damaged file, `{out}` a
    /// fresh path for what the command writes.
    args: Vec<&'static str>,
}

fn targets(kind: Kind, case: usize) -> Target {
    let r = runs();
    let resume = vec!["evolve", "--out", "{dir}", "--resume", "--quiet"];
    let report = vec!["report", "{dir}", "--out", "{out}"];
    let replay = vec![
        "replay",
        "--archive",
        "{dir}/archive.ron",
        "--best",
        "--headless",
    ];
    let even = case.is_multiple_of(2);
    let (run, file, args) = match kind {
        Kind::Checkpoint if even => (&r.mhet_stopped, "checkpoint.ron", resume),
        Kind::Checkpoint => (&r.ashet_stopped, "checkpoint.ron", resume),
        Kind::Metrics if even => (&r.mhet_stopped, "metrics.csv", resume),
        Kind::Metrics => (&r.mhet, "metrics.csv", report),
        Kind::Experiment if even => (&r.mhet_stopped, "experiment.ron", resume),
        Kind::Experiment => (&r.mhet, "experiment.ron", replay),
        Kind::Archive if even => (&r.mhet, "archive.ron", replay),
        Kind::Archive => (
            &r.shom,
            "archive.ron",
            vec!["reference", "--out", "{out}", "{dir}"],
        ),
        Kind::Population if even => (&r.mhet, "population.ron", resume),
        Kind::Population => (&r.mhet, "population.ron", report),
        Kind::Reference if even => (&r.ashet_stopped, "reference.ron", resume),
        Kind::Reference => {
            return Target {
                run: None,
                file: "reference.ron",
                original: r.reference.clone(),
                args: vec![
                    "evolve",
                    "--scene",
                    "scenes/easy.ron",
                    "--algorithm",
                    "ashet",
                    "--reference",
                    "{file}",
                    "--population",
                    "6",
                    "--generations",
                    "2",
                    "--quiet",
                    "--out",
                    "{out}",
                ],
            };
        }
        Kind::Genome => {
            return Target {
                run: None,
                file: "genome.ron",
                original: Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("tests/data/champion-shom-easy.ron"),
                args: vec![
                    "evaluate",
                    "--scene",
                    "scenes/easy.ron",
                    "--genome",
                    "{file}",
                    "--trials",
                    "1",
                ],
            };
        }
    };
    Target {
        run: Some(run.clone()),
        file,
        original: run.join(file),
        args,
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
    }
}

/// What a command did with one file.
struct Outcome {
    accepted: bool,
    /// Everything the case's directory held afterwards, and what the command wrote.
    after: Vec<(String, Vec<u8>)>,
    written: Vec<(String, Vec<u8>)>,
    log: String,
}

/// Runs the target on `contents` in a fresh directory under `work`.
fn feed(kind: Kind, case: usize, contents: &[u8], work: &Path) -> Result<Outcome, String> {
    let target = targets(kind, case);
    let dir = work.join(format!("case-{case}"));
    let _ = std::fs::remove_dir_all(&dir);
    let file = match &target.run {
        Some(run) => {
            copy_dir(run, &dir);
            dir.join(target.file)
        }
        None => {
            std::fs::create_dir_all(&dir).unwrap();
            dir.join(target.file)
        }
    };
    std::fs::write(&file, contents).unwrap();
    let before = snapshot(&dir);
    let out = work.join(format!("out-{case}"));
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&out);
    let args: Vec<String> = target
        .args
        .iter()
        .map(|a| {
            a.replace("{dir}", dir.to_str().unwrap())
                .replace("{file}", file.to_str().unwrap())
                .replace("{out}", out.to_str().unwrap())
        })
        .collect();
    let output = output_within(sheepdog().args(&args), LIMIT);
    let log = printed(&output);
    if log.contains("panicked") || output.status.code() == Some(101) {
        return Err(format!("{args:?} panicked:\n{log}"));
    }
    let accepted = output.status.success();
    let after = snapshot(&dir);
    let written = if out.is_dir() {
        snapshot(&out)
    } else if out.exists() {
        vec![(String::new(), std::fs::read(&out).unwrap())]
    } else {
        Vec::new()
    };
    if !accepted {
        if !log.contains(target.file) {
            return Err(format!(
                "{args:?} refused the file without naming it:\n{log}"
            ));
        }
        if after != before {
            return Err(format!(
                "{args:?} refused the file but changed the directory:\n{log}"
            ));
        }
        if !written.is_empty() {
            return Err(format!(
                "{args:?} refused the file but wrote {}",
                out.display()
            ));
        }
    }
    let outcome = Outcome {
        accepted,
        after,
        written,
        log,
    };
    if accepted {
        check_accepted(kind, case, &dir, &outcome)?;
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&out);
    Ok(outcome)
}

/// What an accepted command left must itself be valid: a resumed run is finished and
/// reads back whole.
fn check_accepted(kind: Kind, case: usize, dir: &Path, outcome: &Outcome) -> Result<(), String> {
    let target = targets(kind, case);
    if target.args[0] == "evolve" {
        let run = if target.args.contains(&"--resume") {
            dir.to_path_buf()
        } else {
            dir.with_file_name(format!("out-{case}"))
        };
        match RunDir::new(&run).status() {
            Ok(RunStatus::Finished) => {}
            other => {
                return Err(format!(
                    "the resumed run is not a valid finished run: {other:?}\n{}",
                    outcome.log
                ));
            }
        }
    }
    Ok(())
}

/// Damages the `file` of `kind` `CASES` times and feeds each to its command.
fn fuzz(kind: Kind) {
    let seed = fuzz_seed();
    let mut rng = Rng::new(seed ^ (kind as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let work = tempfile::tempdir().unwrap();
    let mut refused = 0;
    for case in 0..CASES {
        let target = targets(kind, case);
        let original = std::fs::read(&target.original).unwrap();
        let m = mutate(&mut rng, &original, kind == Kind::Metrics);
        let context = format!(
            "fuzz seed {seed}, {kind:?} case {case} ({}: {})",
            target.file, m.what
        );
        let outcome =
            feed(kind, case, &m.text, work.path()).unwrap_or_else(|e| panic!("{context}: {e}"));
        let unchanged = same_value(kind, &original, &m.text);
        if outcome.accepted && m.breaks && !unchanged {
            panic!(
                "{context}: a file this damage cannot leave valid was accepted:\n{}",
                outcome.log
            );
        }
        if unchanged {
            // The same value must give the same result as the original file does.
            let clean = feed(kind, case, &original, work.path())
                .unwrap_or_else(|e| panic!("{context}, on the original file: {e}"));
            assert!(
                outcome.accepted,
                "{context}: an unchanged file was refused:\n{}",
                outcome.log
            );
            assert!(
                same_results(&outcome, &clean, target.file),
                "{context}: an unchanged file gave another result than the original"
            );
        }
        if std::env::var_os("SHEEPDOG_FUZZ_VERBOSE").is_some() {
            let said = outcome
                .log
                .lines()
                .find(|l| l.contains(target.file))
                .unwrap_or("");
            let verdict = if outcome.accepted {
                "accepted"
            } else {
                "refused"
            };
            eprintln!("{context}: {verdict}: {said}");
        }
        refused += usize::from(!outcome.accepted);
    }
    eprintln!("{kind:?}: {CASES} damaged files, {refused} refused, the rest still valid");
    assert!(
        refused > CASES / 4,
        "{kind:?}: too few damaged files were refused to have tested much"
    );
}

/// Two outcomes wrote the same results: the same final archive and population (wall times
/// aside), the damaged file itself left out, since its bytes were the input.
fn same_results(a: &Outcome, b: &Outcome, damaged: &str) -> bool {
    let strip = |files: &[(String, Vec<u8>)]| -> Vec<(String, Vec<u8>)> {
        files
            .iter()
            .filter(|(name, _)| name.ends_with("archive.ron") || name.ends_with("population.ron"))
            .filter(|(name, _)| name != damaged)
            .cloned()
            .collect()
    };
    strip(&a.after) == strip(&b.after) && strip(&a.written) == strip(&b.written)
}

#[test]
fn damaged_checkpoints_are_refused_or_still_valid() {
    fuzz(Kind::Checkpoint);
}

#[test]
fn damaged_metrics_are_refused_or_still_valid() {
    fuzz(Kind::Metrics);
}

#[test]
fn damaged_experiments_are_refused_or_still_valid() {
    fuzz(Kind::Experiment);
}

#[test]
fn damaged_archives_are_refused_or_still_valid() {
    fuzz(Kind::Archive);
}

#[test]
fn damaged_populations_are_refused_or_still_valid() {
    fuzz(Kind::Population);
}

#[test]
fn damaged_reference_archives_are_refused_or_still_valid() {
    fuzz(Kind::Reference);
}

#[test]
fn damaged_genomes_are_refused_or_still_valid() {
    fuzz(Kind::Genome);
}

/// The hand-made damage the fuzzing generalises, each with what the tool must say.
#[test]
fn the_damage_a_user_reported_is_refused_with_the_field_named() {
    let r = runs();
    let work = tempfile::tempdir().unwrap();
    let checkpoint = std::fs::read_to_string(r.mhet_stopped.join("checkpoint.ron")).unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "one weight lost",
            remove_first_number_after(&checkpoint, "genome: Weights(["),
            "evolution.population[0].genome",
        ),
        (
            "a weight of 7.5",
            replace_first_number_after(&checkpoint, "genome: Weights([", "7.5"),
            "evolution.population[0].genome[0]",
        ),
        (
            "a fitness of NaN",
            replace_first_number_after(&checkpoint, "fitness: ", "NaN"),
            "evolution.population[0].fitness",
        ),
        (
            "generation 5000 of 3",
            replace_first_number_after(&checkpoint, "generation: ", "5000"),
            "evolution.generation",
        ),
    ];
    for (what, text, field) in cases {
        let dir = work.path().join(what.replace(' ', "-"));
        copy_dir(&r.mhet_stopped, &dir);
        std::fs::write(dir.join("checkpoint.ron"), &text).unwrap();
        let before = snapshot(&dir);
        let out = output_within(
            sheepdog().args([
                "evolve",
                "--out",
                dir.to_str().unwrap(),
                "--resume",
                "--quiet",
            ]),
            LIMIT,
        );
        let log = printed(&out);
        assert!(!out.status.success(), "{what}: accepted:\n{log}");
        assert!(log.contains(&format!("field `{field}`")), "{what}: {log}");
        assert!(
            log.contains("checkpoint.ron:"),
            "{what}: the file and line: {log}"
        );
        assert!(log.contains("--force"), "{what}: how to recover: {log}");
        assert_eq!(snapshot(&dir), before, "{what}: the run was changed");
    }
    // An elite in a cell outside the grid, in the final archive.
    let archive = std::fs::read_to_string(r.mhet.join("archive.ron")).unwrap();
    let damaged = replace_first_number_after(&archive, "cell: (", "99");
    let dir = work.path().join("cell");
    copy_dir(&r.mhet, &dir);
    std::fs::write(dir.join("archive.ron"), damaged).unwrap();
    let out = output_within(
        sheepdog().args([
            "replay",
            "--archive",
            dir.join("archive.ron").to_str().unwrap(),
            "--best",
            "--headless",
        ]),
        LIMIT,
    );
    let log = printed(&out);
    assert!(!out.status.success(), "{log}");
    assert!(log.contains("field `elites[0].cell`"), "{log}");
    assert!(log.contains("is outside a grid of"), "{log}");
}

/// `text` without the first number after `marker` (and the separator after it).
fn remove_first_number_after(text: &str, marker: &str) -> String {
    let at = text.find(marker).unwrap() + marker.len();
    let (a, b) = numbers(&text.as_bytes()[at..])[0];
    let end = text[at + b..]
        .find(|c: char| c != ',' && c != ' ')
        .map_or(b, |k| b + k);
    format!("{}{}", &text[..at + a], &text[at + end..])
}

fn replace_first_number_after(text: &str, marker: &str, with: &str) -> String {
    let at = text.find(marker).unwrap() + marker.len();
    let (a, b) = numbers(&text.as_bytes()[at..])[0];
    format!("{}{with}{}", &text[..at + a], &text[at + b..])
}
