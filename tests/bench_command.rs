//! `sheepdog bench`, run as a user runs it: throughput, under a perturbation, as the swarm
//! grows, and the ratios of perturbed and randomised trials to unperturbed ones.

mod common;

use common::files::in_crate;
use common::spawn::{assert_refused, json, run};

#[test]
fn bench_json_reports_throughput() {
    let out = json(&run(&[
        "bench",
        "--scene",
        "scenes/difficult.ron",
        "--seconds",
        "0.2",
        "--threads",
        "2",
        "--json",
    ]));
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
    let out = json(&run(&args("noise-0.1")));
    assert_eq!(out["perturbation"], "noise-0.1");
    assert_eq!(out["runs"].as_array().unwrap().len(), 1);
    assert!(out["trials_per_second"].as_f64().unwrap() > 0.0);
    let err = assert_refused(&run(&args("noise-9")));
    assert!(
        err.contains("no perturbation named `noise-9`") && err.contains("noise-0.1"),
        "{err}"
    );
    let err = assert_refused(&run(&[
        "bench",
        "--perturbations",
        "scenes/perturbations.ron",
    ]));
    assert!(err.contains("--perturbations names the file of"), "{err}");
    let err = assert_refused(&run(&[
        "bench",
        "--animation",
        "--perturbation",
        "noise-0.1",
    ]));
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
    let out = json(&run(&with_json));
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
    let err = assert_refused(&run(&threads));
    assert!(
        err.contains("--scaling") && err.contains("--threads"),
        "{err}"
    );
}

#[test]
fn bench_times_every_perturbation_against_the_unperturbed_scene() {
    let out = json(&run(&[
        "bench",
        "--scene",
        "difficult",
        "--every-perturbation",
        "--seconds",
        "0.05",
        "--rounds",
        "3",
        "--json",
    ]));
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

#[test]
fn bench_times_randomised_training_against_the_unperturbed_scene() {
    let environments = in_crate("scenes/environments.ron");
    let out = json(&run(&[
        "bench",
        "--training",
        environments.to_str().unwrap(),
        "--seconds",
        "0.05",
        "--rounds",
        "2",
        "--json",
    ]));
    assert_eq!(
        (out["environments"].as_u64(), out["rounds"].as_u64()),
        (Some(27), Some(2))
    );
    let ratios = out["ratios"].as_array().unwrap();
    assert_eq!(ratios.len(), 2);
    assert!(ratios.iter().all(|r| r.as_f64().unwrap() > 0.0), "{out}");
    let err = assert_refused(&run(&["bench", "--rounds", "2"]));
    assert!(err.contains("--rounds"), "{err}");
}
