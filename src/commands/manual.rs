//! `sheepdog manual` (hidden): the command reference, the man pages and the list of
//! searches, generated from the command line's own definitions and the registry so that no
//! flag or algorithm can be missing from them.

use crate::evo::{Algorithm, GenomeKind, Keeps};
use crate::experiment::atomic::write_if_changed;
use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Directory to write into: CLI.md, searches.md, and man/ with one page per command.
    #[arg(long, default_value = "docs")]
    out: PathBuf,
}

/// The reference's opening: what it is and how it is kept current.
const PREAMBLE: &str = "This file is generated from the command line's definitions by \
`sheepdog manual --out docs`, which also writes the man pages in `docs/man/`; \
`tests/cli_reference.rs` fails when either differs from what the code generates. \
Run that command after changing a command's arguments or help.\n\n";

/// Writes `out/CLI.md` and `out/man/sheepdog*.1` for `command`, the whole command line.
pub fn run(args: Args, command: clap::Command) -> Result<()> {
    let man = args.out.join("man");
    std::fs::create_dir_all(&man).with_context(|| format!("cannot create {}", man.display()))?;
    let markdown = reference_markdown(&command);
    write_if_changed(&args.out.join("CLI.md"), markdown.as_bytes())?;
    write_if_changed(
        &args.out.join("searches.md"),
        searches_markdown().as_bytes(),
    )?;
    clap_mangen::generate_to(command, &man)
        .with_context(|| format!("cannot write the man pages into {}", man.display()))?;
    outln!(
        "wrote {}, {} and the man pages in {}",
        args.out.join("CLI.md").display(),
        args.out.join("searches.md").display(),
        man.display()
    );
    Ok(())
}

/// The whole command line as one Markdown page, with a table of contents.
fn reference_markdown(command: &clap::Command) -> String {
    let options = clap_markdown::MarkdownOptions::new()
        .title("The `sheepdog` command line".to_owned())
        .show_footer(false);
    let body = clap_markdown::help_markdown_command_custom(command, &options);
    // The preamble goes after the title line.
    match body.split_once('\n') {
        Some((title, rest)) => format!("{title}\n\n{PREAMBLE}{}", rest.trim_start()),
        None => body,
    }
}

/// Every registered search, in the study's order, as a table.
fn searches_markdown() -> String {
    let mut md = String::from(
        "# The searches\n\nEvery algorithm the tool runs, in the study's order: what `--algorithm`, \
         the workbench's Algorithm menu, `sheepdog.algorithms()` in Python and study files \
         (`algorithm:`, by its identifier) take. Generated from the registry \
         (`src/evo/search/registry.rs`) by `sheepdog manual --out docs`; docs/MODEL.md §9 \
         states each.\n\n| name | file identifier | tables call it | genome | keeps | what it is |\n|---|---|---|---|---|---|\n",
    );
    for a in Algorithm::all() {
        let s = a.search();
        let genome = match s.genome() {
            GenomeKind::Homogeneous => "one controller",
            GenomeKind::Heterogeneous => "one controller per dog",
            GenomeKind::Allocation => "an allocation",
        };
        let keeps = match s.keeps() {
            Keeps::Population => "population",
            Keeps::Archive => "archive",
        };
        md.push_str(&format!(
            "| `{}` | `{}` | {} | {genome} | {keeps} | {} |\n",
            s.name(),
            s.identifier(),
            s.label(),
            s.about()
        ));
    }
    md
}
