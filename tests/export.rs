//! `sheepdog export FILE --csv`: archives and populations of every genome kind as CSV,
//! read back with the csv crate and checked number by number against the file.

mod common;

use common::spawn::{run, run_ok, sheepdog};
use sheepdog::evo::{Archive, Genome, Individual};
use sheepdog::experiment::atomic::write_ron_atomic;
use sheepdog::sim::Descriptors;
use sheepdog::sim::network::GENES;
use sheepdog::sim::rng::Rng;
use std::path::Path;

fn individuals(n: usize, genome: impl Fn(&mut Rng) -> Genome) -> Vec<Individual> {
    let mut rng = Rng::new(7);
    (0..n)
        .map(|_| Individual {
            genome: genome(&mut rng),
            fitness: rng.unit(),
            descriptors: Descriptors {
                dog_dog: rng.unit(),
                dog_sheep: rng.unit(),
                dog_pen: rng.unit(),
            },
            // Seeds above 2⁶³ too: they must survive as unsigned integers.
            seeds: (0..3).map(|_| rng.next_u64()).collect(),
            environment: vec![],
        })
        .collect()
}

fn weights(n: usize) -> impl Fn(&mut Rng) -> Genome {
    move |rng| Genome::Weights((0..n).map(|_| rng.uniform(-1.0, 1.0)).collect())
}

fn export(file: &Path) -> (Vec<String>, Vec<csv::StringRecord>) {
    let out = run_ok(sheepdog().args(["export", file.to_str().unwrap(), "--csv"]));
    let mut reader = csv::Reader::from_reader(out.stdout.as_slice());
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader.records().map(Result::unwrap).collect();
    (header, rows)
}

/// The genome's values as the CSV must hold them.
fn genes(g: &Genome) -> Vec<f64> {
    match g {
        Genome::Weights(w) => w.clone(),
        Genome::Allocation(a) => a.iter().map(|&k| k as f64).collect(),
    }
}

/// Every number of `row` against the individual it exports.
fn check_row(header: &[String], row: &csv::StringRecord, first: usize, ind: &Individual) {
    let number = |k: usize| -> f64 { row[k].parse().unwrap() };
    assert_eq!(row.len(), header.len());
    assert_eq!(number(first), ind.fitness, "fitness");
    assert_eq!(number(first + 1), ind.descriptors.dog_dog);
    assert_eq!(number(first + 2), ind.descriptors.dog_sheep);
    assert_eq!(number(first + 3), ind.descriptors.dog_pen);
    for (t, seed) in ind.seeds.iter().enumerate() {
        assert_eq!(header[first + 4 + t], format!("seed_{t}"));
        assert_eq!(row[first + 4 + t].parse::<u64>().unwrap(), *seed);
    }
    let g = first + 4 + ind.seeds.len();
    let want = genes(&ind.genome);
    assert_eq!(row.len() - g, want.len(), "one column per gene");
    for (k, w) in want.iter().enumerate() {
        assert_eq!(number(g + k), *w, "gene {k} ({})", header[g + k]);
    }
}

/// Draws one genome.
type MakeGenome = Box<dyn Fn(&mut Rng) -> Genome>;

#[test]
fn archives_of_every_genome_kind_round_trip_through_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let kinds: [(&str, MakeGenome, &str); 3] = [
        ("homogeneous", Box::new(weights(GENES)), "w109"),
        ("heterogeneous", Box::new(weights(GENES * 4)), "dog3_w109"),
        (
            "allocation",
            Box::new(|rng: &mut Rng| {
                Genome::Allocation((0..5).map(|_| rng.below(40) as u32).collect())
            }),
            "dog4",
        ),
    ];
    for (name, genome, last_column) in kinds {
        let mut archive = Archive::new(9);
        for ind in individuals(60, genome) {
            archive.insert(&ind);
        }
        let path = tmp.path().join(format!("{name}.ron"));
        write_ron_atomic(&path, &archive).unwrap();
        let (header, rows) = export(&path);
        assert_eq!(
            &header[..4],
            ["cell_d", "cell_s", "cell_p", "fitness"],
            "{name}"
        );
        assert_eq!(header.last().unwrap(), last_column, "{name}");
        assert_eq!(rows.len(), archive.size(), "{name}: one row per elite");
        for (row, elite) in rows.iter().zip(archive.elites()) {
            let cell: Vec<u32> = (0..3).map(|k| row[k].parse().unwrap()).collect();
            assert_eq!(cell, elite.cell, "{name}");
            check_row(&header, row, 3, &elite.individual());
        }
    }
}

#[test]
fn a_population_round_trips_through_csv_and_a_file_out() {
    let tmp = tempfile::tempdir().unwrap();
    let population = individuals(12, weights(GENES));
    let path = tmp.path().join("population.ron");
    write_ron_atomic(&path, &population).unwrap();
    let (header, rows) = export(&path);
    assert_eq!(header[0], "individual");
    assert_eq!(rows.len(), population.len());
    for (k, (row, ind)) in rows.iter().zip(&population).enumerate() {
        assert_eq!(row[0].parse::<usize>().unwrap(), k);
        check_row(&header, row, 1, ind);
    }
    let out = tmp.path().join("population.csv");
    run_ok(
        sheepdog()
            .args(["export", path.to_str().unwrap(), "--csv", "--out"])
            .arg(&out),
    );
    assert_eq!(
        csv::Reader::from_path(&out).unwrap().records().count(),
        population.len()
    );
}

#[test]
fn what_is_not_an_archive_or_a_population_is_refused_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("scene.ron");
    std::fs::copy("scenes/easy.ron", &path).unwrap();
    let out = run(&["export", path.to_str().unwrap(), "--csv"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("scene.ron:"), "{err}");
    assert!(out.stdout.is_empty(), "nothing written from a bad file");

    let out = run(&["export", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "no format asked for");
    assert!(String::from_utf8_lossy(&out.stderr).contains("--csv"));
}

#[test]
fn an_empty_archive_exports_a_header_and_no_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("empty.ron");
    write_ron_atomic(&path, &Archive::new(9)).unwrap();
    let (header, rows) = export(&path);
    assert_eq!(
        header,
        [
            "cell_d",
            "cell_s",
            "cell_p",
            "fitness",
            "dog_dog",
            "dog_sheep",
            "dog_pen"
        ]
    );
    assert!(rows.is_empty());
}
