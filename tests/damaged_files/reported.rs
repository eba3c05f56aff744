//! The damage users reported, by hand: each refused with the field it is in named.

use crate::common::evolve::evolve;
use crate::common::files::{copy_dir, snapshot};
use crate::common::spawn::{assert_refused, output_within, printed, sheepdog};
use crate::mutation::numbers;
use crate::runs::runs;
use crate::targets::LIMIT;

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
        let out = evolve().out(&dir).resume().run_within(LIMIT);
        let log = printed(&out);
        assert_refused(&out);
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
    assert_refused(&out);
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
