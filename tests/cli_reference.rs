//! The command reference (docs/CLI.md), the list of searches (docs/searches.md) and the
//! man pages (docs/man/) are what the code generates: a flag or a search added, renamed or
//! reworded without regenerating them fails here.

mod common;

use common::files::in_crate;
use common::spawn::{assert_ok, output, sheepdog};
use std::collections::BTreeMap;
use std::path::Path;

const REGENERATE: &str = "regenerate them with `cargo run -- manual --out docs`";

/// `dir/CLI.md` and every file of `dir/man/`, by their paths relative to `dir`.
fn files(dir: &Path) -> BTreeMap<String, String> {
    let mut found = BTreeMap::new();
    for page in ["CLI.md", "searches.md"] {
        let text = std::fs::read_to_string(dir.join(page)).unwrap_or_default();
        found.insert(page.to_owned(), text);
    }
    for entry in std::fs::read_dir(dir.join("man")).into_iter().flatten() {
        let path = entry.unwrap().path();
        let name = format!("man/{}", path.file_name().unwrap().to_string_lossy());
        found.insert(name, std::fs::read_to_string(&path).unwrap());
    }
    found
}

#[test]
fn the_committed_reference_is_what_the_code_generates() {
    let out = tempfile::tempdir().unwrap();
    assert_ok(&output(
        sheepdog().args(["manual", "--out"]).arg(out.path()),
    ));
    let generated = files(out.path());
    let committed = files(&in_crate("docs"));
    assert!(
        generated.len() > 10,
        "a page per command: {:?}",
        generated.keys()
    );
    let names = |m: &BTreeMap<String, String>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(
        names(&committed),
        names(&generated),
        "docs/CLI.md and docs/man/ hold other files than the code generates: {REGENERATE}"
    );
    for (name, text) in &generated {
        assert!(
            committed[name] == *text,
            "docs/{name} differs from what the code generates: {REGENERATE}"
        );
    }
}

#[test]
fn the_reference_lists_every_flag_help_prints() {
    let reference = std::fs::read_to_string(in_crate("docs/CLI.md")).unwrap();
    assert!(
        !reference.contains("## `sheepdog manual`"),
        "the hidden command has no section"
    );
    for command in ["evolve", "bench", "robustness"] {
        let help = output(sheepdog().args([command, "--help"]));
        assert_ok(&help);
        let help = String::from_utf8_lossy(&help.stdout);
        let section = reference
            .split(&format!("## `sheepdog {command}`"))
            .nth(1)
            .unwrap_or_else(|| panic!("docs/CLI.md has a section for {command}"));
        let section = section.split("\n## ").next().unwrap();
        // The options' own lines: "  -s, --scene <SCENE>  Scene to …" or "      --json  …".
        let flags = help
            .lines()
            .map(str::trim_start)
            .filter(|line| line.starts_with('-'))
            .filter_map(|line| line.split_whitespace().find(|w| w.starts_with("--")))
            .map(|w| w.trim_end_matches(','))
            .filter(|w| *w != "--help" && *w != "--version");
        for flag in flags {
            assert!(
                section.contains(&format!("`{flag}")),
                "docs/CLI.md lists {command} {flag}"
            );
        }
    }
}
