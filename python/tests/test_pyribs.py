"""A short pyribs CMA-ME loop recorded with `sheepdog.Run`: the run it saves is one that
`sheepdog replay` confirms elite by elite, `report` takes, and `read_archive` reads as
`export --csv` writes it."""

import csv
import io
import shutil

import numpy as np
import pytest

import sheepdog

ribs = pytest.importorskip("ribs")
from ribs.archives import GridArchive  # noqa: E402
from ribs.emitters import EvolutionStrategyEmitter  # noqa: E402
from ribs.schedulers import Scheduler  # noqa: E402


@pytest.fixture(scope="module")
def cma_me_run(tmp_path_factory):
    scene = sheepdog.Scene.load("easy")
    archive = GridArchive(solution_dim=sheepdog.GENES, dims=[9, 9, 9], ranges=[(0, 1)] * 3, seed=1)
    emitters = [
        EvolutionStrategyEmitter(
            archive,
            x0=np.zeros(sheepdog.GENES),
            sigma0=0.3,
            ranker="2imp",
            batch_size=6,
            seed=k,
        )
        for k in range(2)
    ]
    scheduler = Scheduler(archive, emitters)
    run = sheepdog.Run(scene, search="CMA-ME", seed=7)
    for _ in range(4):
        solutions = scheduler.ask()
        e = run.evaluate(np.clip(solutions, -1, 1))
        scheduler.tell(e.fitness, e.descriptors)
    dir = tmp_path_factory.mktemp("cma-me")
    run.save(dir)
    return dir, run, archive


def test_every_elite_replays_to_its_record(cma_me_run, cli_json):
    dir, run, ribs_archive = cma_me_run
    frame = sheepdog.read_archive(dir / "archive.ron")
    assert len(frame) == len(ribs_archive), "the run keeps an elite wherever pyribs does"
    assert frame["fitness"].max() == ribs_archive.stats.obj_max
    best = cli_json("replay", "--archive", dir / "archive.ron", "--best", "--headless")
    assert best["matches_record"] is True
    for row in frame.head(3).itertuples():
        cell = f"{row.cell_d},{row.cell_s},{row.cell_p}"
        replayed = cli_json("replay", "--archive", dir / "archive.ron", "--cell", cell, "--headless")
        assert replayed["matches_record"] is True, cell
        assert replayed["fitness"] == row.fitness


def test_read_archive_is_what_export_writes(cma_me_run, cli):
    dir, _, _ = cma_me_run
    exported = cli("export", dir / "archive.ron", "--csv").stdout
    rows = list(csv.DictReader(io.StringIO(exported)))
    frame = sheepdog.read_archive(dir / "archive.ron")
    assert list(frame.columns) == list(rows[0].keys())
    assert len(frame) == len(rows)
    for k, row in enumerate(rows):
        for column, text in row.items():
            value = frame[column].iloc[k]
            expected = float(text) if column.startswith(("fitness", "dog", "w")) else int(text)
            assert value == expected, (k, column)
    assert frame["seed_0"].dtype == np.uint64
    population = sheepdog.read_population(dir / "population.ron")
    assert len(population) == 12 and population["individual"].tolist() == list(range(12))


def test_the_run_is_one_report_and_the_command_line_take(cma_me_run, cli, tmp_path):
    dir, run, _ = cma_me_run
    assert run.generation == 4 and run.evaluations == 48
    cli("report", dir, "--out", tmp_path / "report")
    assert (tmp_path / "report" / "REPORT.md").exists()
    assert run.metrics["evaluations"].tolist() == [12, 24, 36, 48]


def test_the_report_keeps_the_search_apart_from_mhom_and_compares_the_two(cma_me_run, cli, tmp_path):
    dir, _, _ = cma_me_run
    study = tmp_path / "study"
    shutil.copytree(dir, study / "cma-me-easy" / "run-1")
    mhom = sheepdog.Evolution(scene="easy", algorithm="mhom", population=12, generations=4, seed=7)
    while not mhom.finished:
        mhom.advance()
    mhom.save(study / "mhom-easy" / "run-1")
    cli("report", study, "--out", tmp_path / "report")
    report = (tmp_path / "report" / "REPORT.md").read_text()
    assert "| cma-me-easy | CMA-ME | easy | 1 |" in report, "the runs table names the search"
    assert "Table 5.8" in report and "MHOM vs CMA-ME" in report
    ranking = report.split("Table 5.6", 1)[1].split("\n\n#", 1)[0]
    assert "CMA-ME " in ranking and "MHOM " in ranking, "ranked apart"
