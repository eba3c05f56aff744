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
fn bench_json_reports_throughput() {
    let out = json(&run(
        &[
            "bench",
            "--scene",
            "scenes/difficult.ron",
            "--seconds",
            "0.2",
            "--threads",
            "2",
            "--json",
        ],
        None,
    ));
    assert_eq!(out["scene"], "difficult");
    assert_eq!(out["threads"], 2);
    assert!(out["trials_per_second"].as_f64().unwrap() > 0.0);
    let runs = out["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["threads"], 1);
    // agent-steps = trials × (10 dogs + 20 sheep) × 800 steps.
    let r = &runs[1];
    let ratio =
        r["agent_steps_per_second"].as_f64().unwrap() / r["trials_per_second"].as_f64().unwrap();
    assert!((ratio - 30.0 * 800.0).abs() < 1e-6);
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

#[test]
fn bench_measures_a_perturbation_by_name_and_refuses_an_unknown_one() {
    let args = |name: &'static str| {
        [
            "bench",
            "--scene",
            "easy",
            "--seconds",
            "0.2",
            "--threads",
            "1",
            "--perturbation",
            name,
            "--json",
        ]
    };
    let out = json(&run(&args("noise-0.1"), None));
    assert_eq!(out["perturbation"], "noise-0.1");
    assert_eq!(out["runs"].as_array().unwrap().len(), 1);
    assert!(out["trials_per_second"].as_f64().unwrap() > 0.0);
    let err = assert_refused(&run(&args("noise-9"), None));
    assert!(
        err.contains("no perturbation named `noise-9`") && err.contains("noise-0.1"),
        "{err}"
    );
    let err = assert_refused(&run(
        &["bench", "--perturbations", "scenes/perturbations.ron"],
        None,
    ));
    assert!(err.contains("--perturbations names the file of"), "{err}");
    let err = assert_refused(&run(
        &["bench", "--animation", "--perturbation", "noise-0.1"],
        None,
    ));
    assert!(
        err.contains("--perturbation") && err.contains("--animation"),
        "{err}"
    );
}

#[test]
fn bench_scaling_times_the_scene_at_four_sizes_of_the_same_density() {
    // A small scene, so that its ×8 (128 dogs, 64 sheep) runs in a moment.
    let tmp = tempfile::tempdir().unwrap();
    let easy = std::fs::read_to_string(in_crate("scenes/easy.ron")).unwrap();
    let small = easy
        .replacen("count: 20,", "count: 2,", 1)
        .replacen("count: 10,", "count: 1,", 1)
        .replacen("steps_per_trial: 800", "steps_per_trial: 50", 1);
    let scene = tmp.path().join("small.ron");
    std::fs::write(&scene, small).unwrap();
    let args = ["bench", "--scene", scene.to_str().unwrap(), "--scaling"];
    let mut with_json = args.to_vec();
    with_json.extend(["--seconds", "0.05", "--rounds", "3", "--json"]);
    let out = json(&run(&with_json, None));
    assert_eq!(
        (out["threads"].as_u64(), out["rounds"].as_u64()),
        (Some(1), Some(3))
    );
    let rows = out["scales"].as_array().unwrap();
    let sizes: Vec<(u64, u64, u64)> = rows
        .iter()
        .map(|r| {
            let n = |key: &str| r[key].as_u64().unwrap();
            (n("k"), n("dogs"), n("sheep"))
        })
        .collect();
    assert_eq!(sizes, vec![(1, 2, 1), (2, 8, 4), (4, 32, 16), (8, 128, 64)]);
    assert_eq!(rows[0]["of_first"], 1.0);
    // Each round's fraction is of that round's k = 1; the figures are the medians of the
    // three rounds.
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[1]
    };
    let rounds = |r: &serde_json::Value, key: &str| -> Vec<f64> {
        let rounds = r["rounds"].as_array().unwrap();
        rounds.iter().map(|x| x[key].as_f64().unwrap()).collect()
    };
    let firsts = rounds(&rows[0], "agent_steps_per_second");
    for r in rows {
        let rates = rounds(r, "agent_steps_per_second");
        assert_eq!(rates.len(), 3);
        assert!(rates.iter().all(|&x| x > 0.0));
        let fractions = rounds(r, "of_first");
        for ((f, rate), first) in fractions.iter().zip(&rates).zip(&firsts) {
            assert!((f - rate / first).abs() < 1e-12);
        }
        assert_eq!(r["agent_steps_per_second"].as_f64(), Some(median(rates)));
        assert_eq!(r["of_first"].as_f64(), Some(median(fractions)));
    }
    let mut threads = args.to_vec();
    threads.extend(["--threads", "2"]);
    let err = assert_refused(&run(&threads, None));
    assert!(
        err.contains("--scaling") && err.contains("--threads"),
        "{err}"
    );
}

#[test]
fn bench_times_every_perturbation_against_the_unperturbed_scene() {
    let out = json(&run(
        &[
            "bench",
            "--scene",
            "difficult",
            "--every-perturbation",
            "--seconds",
            "0.05",
            "--rounds",
            "3",
            "--json",
        ],
        None,
    ));
    assert_eq!(
        (out["threads"].as_u64(), out["rounds"].as_u64()),
        (Some(1), Some(3))
    );
    let rows = out["perturbations"].as_array().unwrap();
    let shipped = std::fs::read_to_string(in_crate("scenes/perturbations.ron")).unwrap();
    assert_eq!(
        rows.len(),
        shipped.matches("(name: \"").count(),
        "one row per perturbation"
    );
    assert_eq!(rows[0]["name"], "nominal");
    assert!(rows.iter().any(|r| r["name"] == "noise-0.3"));
    for r in rows {
        let ratios: Vec<f64> = r["ratios"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(ratios.len(), 3, "{r}");
        assert!(ratios.iter().all(|x| x.is_finite() && *x > 0.0), "{r}");
        let ratio = r["ratio"].as_f64().unwrap();
        let below = ratios.iter().filter(|&&x| x < ratio).count();
        let above = ratios.iter().filter(|&&x| x > ratio).count();
        assert!(
            ratios.contains(&ratio) && below <= 1 && above <= 1,
            "the ratio is the rounds' median: {r}"
        );
    }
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

#[test]
fn bench_times_randomised_training_against_the_unperturbed_scene() {
    let environments = in_crate("scenes/environments.ron");
    let out = json(&run(
        &[
            "bench",
            "--training",
            environments.to_str().unwrap(),
            "--seconds",
            "0.05",
            "--rounds",
            "2",
            "--json",
        ],
        None,
    ));
    assert_eq!(
        (out["environments"].as_u64(), out["rounds"].as_u64()),
        (Some(27), Some(2))
    );
    let ratios = out["ratios"].as_array().unwrap();
    assert_eq!(ratios.len(), 2);
    assert!(ratios.iter().all(|r| r.as_f64().unwrap() > 0.0), "{out}");
    let err = assert_refused(&run(&["bench", "--rounds", "2"], None));
    assert!(err.contains("--rounds"), "{err}");
}
