//! Every kind of file damaged `CASES` times over, each fed to its command: refused
//! cleanly, or still valid.

use crate::common::files::{copy_dir, snapshot};
use crate::common::spawn::{output_within, printed, sheepdog};
use crate::mutation::{fuzz_seed, mutate};
use crate::targets::{Kind, LIMIT, same_value, targets};
use sheepdog::experiment::{RunDir, RunStatus};
use sheepdog::sim::rng::Rng;
use std::path::Path;

/// Mutations per kind of file.
const CASES: usize = 60;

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
        let run = if target.args.iter().any(|a| a == "--resume") {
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
