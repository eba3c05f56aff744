//! The command line, run as a user runs it.

mod common;

use common::files::in_crate;
use common::spawn::{Ran, assert_ok, assert_refused, json, output, sheepdog};
use std::path::Path;

fn run(args: &[&str], threads: Option<&str>) -> Ran {
    let mut cmd = sheepdog();
    cmd.args(args);
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t);
    }
    output(&mut cmd)
}

#[test]
fn evaluate_json_has_the_documented_keys_and_is_thread_independent() {
    let args = [
        "evaluate",
        "--scene",
        "scenes/easy.ron",
        "--random",
        "--seed",
        "4",
        "--json",
    ];
    let one = json(&run(&args, Some("1")));
    let two = json(&run(&args, Some("2")));
    assert_eq!(one, two);
    assert_eq!(one["seed"], 4);
    let captured = one["captured"].as_array().unwrap();
    assert_eq!(captured.len(), 3);
    let mean = captured
        .iter()
        .map(|c| c.as_f64().unwrap() / 10.0)
        .sum::<f64>()
        / 3.0;
    assert!((one["fitness"].as_f64().unwrap() - mean).abs() < 1e-12);
    for key in ["dog_dog", "dog_sheep", "dog_pen"] {
        let d = one["descriptors"][key].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&d), "{key} = {d}");
    }
}

#[test]
fn evaluate_reads_homogeneous_and_per_dog_genome_files() {
    let dir = tempfile::tempdir().unwrap();
    let weights: Vec<String> = (0..110)
        .map(|k| format!("{:.3}", ((k * 37) % 200) as f64 / 100.0 - 1.0))
        .collect();
    let one = dir.path().join("one.ron");
    std::fs::write(&one, format!("[{}]", weights.join(", "))).unwrap();
    // The same controller written out once per dog (20 dogs × 110 weights).
    let per_dog = dir.path().join("per_dog.ron");
    std::fs::write(
        &per_dog,
        format!("[{}]", vec![weights.join(", "); 20].join(",\n")),
    )
    .unwrap();
    let evaluate = |g: &Path| {
        json(&run(
            &[
                "evaluate",
                "--scene",
                "scenes/easy.ron",
                "--genome",
                g.to_str().unwrap(),
                "--trials",
                "2",
                "--json",
            ],
            None,
        ))
    };
    let (a, b) = (evaluate(&one), evaluate(&per_dog));
    assert_eq!(a["captured"].as_array().unwrap().len(), 2);
    assert_eq!(a, b);
}

#[test]
fn bad_genomes_and_scenes_get_clear_errors_and_a_non_zero_exit() {
    let dir = tempfile::tempdir().unwrap();
    let short = dir.path().join("short.ron");
    std::fs::write(&short, "[0.1, 0.2]").unwrap();
    let out = run(
        &[
            "evaluate",
            "--scene",
            "scenes/easy.ron",
            "--genome",
            short.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("short.ron") && err.contains("110") && err.contains("has 2"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");

    let wide = dir.path().join("wide.ron");
    std::fs::write(&wide, format!("[{}, 1.5]", vec!["0.0"; 109].join(", "))).unwrap();
    let out = run(
        &[
            "evaluate",
            "--scene",
            "scenes/easy.ron",
            "--genome",
            wide.to_str().unwrap(),
        ],
        None,
    );
    let err = assert_refused(&out);
    assert!(err.contains("weight 109 is 1.5"), "{err}");

    let scene = dir.path().join("scene.ron");
    let text = std::fs::read_to_string(in_crate("scenes/easy.ron")).unwrap();
    std::fs::write(&scene, text.replace("count: 20,", "count: -3,")).unwrap();
    let out = run(
        &["evaluate", "--scene", scene.to_str().unwrap(), "--random"],
        None,
    );
    let err = assert_refused(&out);
    assert!(
        err.contains("scene.ron:12:") && err.contains("dogs.count"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn the_shipped_scenes_are_found_by_name_from_any_directory() {
    let elsewhere = tempfile::tempdir().unwrap();
    let out = output(sheepdog().current_dir(elsewhere.path()).args([
        "evaluate", "--scene", "medium", "--random", "--trials", "1", "--json",
    ]));
    let v = json(&out);
    assert_eq!(v["scene"], "medium");
    assert_eq!(v["sheep"], 15);
    let out = output(sheepdog().current_dir(elsewhere.path()).args([
        "evaluate",
        "--scene",
        "no-such-scene",
        "--random",
    ]));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-scene"));
}

#[test]
fn evaluate_runs_the_hand_designed_baselines_as_the_library_does() {
    use sheepdog::evo::trial_seed;
    use sheepdog::experiment::baseline_file::load_baseline;
    use sheepdog::sim::{Simulator, Team};
    let sim = Simulator::new(&common::setup::shipped_scene("easy"));
    for name in ["herder", "strombom"] {
        let args = [
            "evaluate",
            "--scene",
            "easy",
            "--controller",
            name,
            "--trials",
            "4",
            "--json",
        ];
        let out = json(&run(&args, None));
        assert_eq!(out["controller"], name);
        let baseline = load_baseline(None, name).unwrap();
        let captured: Vec<u64> = (0..4)
            .map(|k| {
                sim.run_trial(Team::Baseline(&baseline), trial_seed(1, 0, 0, k))
                    .captured as u64
            })
            .collect();
        let shown: Vec<u64> = out["captured"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_u64().unwrap())
            .collect();
        assert_eq!(shown, captured, "{name}");
    }
    // An unknown baseline, a bad parameter file, and a baseline with a genome are refused.
    let unknown = run(
        &["evaluate", "--scene", "easy", "--controller", "collie"],
        None,
    );
    let err = assert_refused(&unknown);
    assert!(err.contains("collie") && err.contains("herder"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("baselines.ron");
    let text = std::fs::read_to_string("scenes/baselines.ron").unwrap();
    std::fs::write(&bad, text.replace("gain: 6.0", "gain: -6.0")).unwrap();
    let out = run(
        &[
            "evaluate",
            "--scene",
            "easy",
            "--controller",
            "herder",
            "--baselines",
            bad.to_str().unwrap(),
        ],
        None,
    );
    let err = assert_refused(&out);
    assert!(
        err.contains("baselines.ron:") && err.contains("`herder.gain`"),
        "{err}"
    );
    let both = run(
        &[
            "evaluate",
            "--scene",
            "easy",
            "--controller",
            "herder",
            "--random",
        ],
        None,
    );
    assert_refused(&both);
}

/// Every argument of every command says in `--help` what it does, and every option that
/// takes a value says its default (or that it is required).
#[test]
fn every_option_in_help_says_what_it_does_and_its_default() {
    let commands = [
        "",
        "evaluate",
        "bench",
        "evolve",
        "reference",
        "batch",
        "report",
        "export",
        "replay",
        "robustness",
        "slurm",
        "status",
    ];
    let mut undocumented = Vec::new();
    for command in commands {
        let mut args: Vec<&str> = command.split_whitespace().collect();
        args.push("--help");
        let out = run(&args, None);
        assert_ok(&out);
        let text = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let mut in_arguments = false;
        for (k, line) in lines.iter().enumerate() {
            if line.ends_with(':') && !line.starts_with(' ') {
                in_arguments = *line == "Arguments:" || *line == "Options:";
                continue;
            }
            let trimmed = line.trim_start();
            let indent = line.len() - trimmed.len();
            // An argument's line: `  -x, --name <VALUE>   help`, `      --name`, `  <DIR>`.
            let is_argument = in_arguments
                && (2..=6).contains(&indent)
                && (trimmed.starts_with('-') || trimmed.starts_with('<'));
            if !is_argument || trimmed.starts_with("-h, --help") || trimmed.starts_with("-V") {
                continue;
            }
            let (name, same_line) = match trimmed.find("  ") {
                Some(at) => (&trimmed[..at], trimmed[at..].trim()),
                None => (trimmed, ""),
            };
            // The help is on the same line, or on the indented lines below (in clap's long
            // form, paragraphs apart, up to the next argument).
            let mut help = same_line.to_string();
            for next in &lines[k + 1..] {
                let t = next.trim_start();
                if t.is_empty() {
                    continue;
                }
                if next.len() - t.len() <= 6 {
                    break;
                }
                help.push(' ');
                help.push_str(t);
            }
            let takes_value = name.starts_with('-') && name.contains('<');
            let says_default = help.contains("[default") || help.contains("required");
            if help.trim().is_empty() || (takes_value && !says_default) {
                undocumented.push(format!("sheepdog {command}: {name}: `{}`", help.trim()));
            }
        }
    }
    assert!(
        undocumented.is_empty(),
        "arguments whose help does not say what they do and their default:\n{}",
        undocumented.join("\n")
    );
}
