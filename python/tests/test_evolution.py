"""The ask–tell `Evolution` makes `sheepdog evolve`'s run bit for bit when its asks are
evaluated by `sheepdog.evaluate` on the seeds they give."""

import csv
import io
from pathlib import Path

import numpy as np
import pytest

import sheepdog


def without_time(text: str):
    rows = list(csv.DictReader(io.StringIO(text)))
    for r in rows:
        del r["elapsed_s"]
    return rows


@pytest.mark.parametrize(
    "algorithm, resampling",
    [
        ("shom", None),
        ("mhom", None),
        ("mhom", "adaptive"),
        ("mhet", "archive"),
        ("cma-me", None),
        ("deep-grid", None),
    ],
)
def test_ask_and_tell_make_the_run_evolve_makes(tmp_path, cli, algorithm, resampling):
    # CMA-ME's five emitters share the population evenly.
    population = 10 if algorithm == "cma-me" else 6
    flags = dict(population=population, generations=4, seed=5)
    theirs = tmp_path / "evolve"
    args = ["evolve", "--scene", "easy", "--algorithm", algorithm, "--quiet", "--out", theirs]
    args += [a for k, v in flags.items() for a in (f"--{k}", v)]
    if resampling:
        args += ["--resampling", resampling]
    cli(*args)

    evo = sheepdog.Evolution(scene="easy", algorithm=algorithm, resampling=resampling, **flags)
    asked_again = 0
    while not evo.finished:
        ask = evo.ask()
        e = sheepdog.evaluate(evo.scene, ask.genomes, seeds=ask.seeds)
        if not evo.tell(e.fitness, e.descriptors):
            asked_again += 1
    if resampling:
        assert asked_again > 0, "re-sampling asks a second time in some generation"
    ours = tmp_path / "python"
    evo.save(ours)

    for name in ["experiment.ron", "archive.ron", "population.ron"]:
        assert (ours / name).read_text() == (theirs / name).read_text(), name
    assert without_time((ours / "metrics.csv").read_text()) == without_time(
        (theirs / "metrics.csv").read_text()
    )
    assert evo.metrics["generation"].tolist() == [1, 2, 3, 4]
    # The saved run is one the command line reads back, every file checked, as finished.
    resumed = cli("evolve", "--resume", "--out", ours)
    assert "nothing left to do" in resumed.stdout + resumed.stderr


def test_advance_evaluates_as_the_loop_does(tmp_path):
    a = sheepdog.Evolution(scene="easy", algorithm="mhom", population=5, generations=3, seed=2)
    b = sheepdog.Evolution(scene="easy", algorithm="mhom", population=5, generations=3, seed=2)
    while not a.finished:
        a.advance()
        ask = b.ask()
        e = sheepdog.evaluate(b.scene, ask.genomes, seeds=ask.seeds)
        b.tell(e.fitness, e.descriptors)
    assert a.archive.equals(b.archive)


def test_a_told_evaluation_of_ones_own_steers_the_run():
    """Python may swap in its own evaluation: the run keeps what it is told."""
    evo = sheepdog.Evolution(scene="easy", algorithm="mhom", population=8, generations=3, seed=1)
    while not evo.finished:
        ask = evo.ask()
        fitness = (ask.genomes[:, 0] + 1) / 2  # a made-up objective
        descriptors = np.clip(np.abs(ask.genomes[:, 1:4]), 0, 1)
        evo.tell(fitness, descriptors)
    archive = evo.archive
    assert archive["fitness"].max() == pytest.approx(evo.metrics["max_fitness"].iloc[-1])
    assert evo.evaluations == 24


def test_a_run_stopped_by_evolve_resumes_in_python_to_the_same_end(tmp_path, cli):
    flags = ["--scene", "easy", "--algorithm", "mhom", "--population", 6, "--generations", 4,
             "--seed", 9, "--resampling", "adaptive", "--quiet"]
    whole, part = tmp_path / "whole", tmp_path / "part"
    cli("evolve", *flags, "--out", whole)
    cli("evolve", *flags, "--out", part, "--stop-after", 2)
    evo = sheepdog.Evolution.resume(part)
    assert (evo.generation, evo.finished) == (2, False)
    while not evo.finished:
        ask = evo.ask()
        e = sheepdog.evaluate(evo.scene, ask.genomes, seeds=ask.seeds)
        evo.tell(e.fitness, e.descriptors)
    evo.save(part, overwrite=True)
    for name in ["archive.ron", "population.ron"]:
        assert (part / name).read_text() == (whole / name).read_text(), name
    assert without_time((part / "metrics.csv").read_text()) == without_time(
        (whole / "metrics.csv").read_text()
    )
    with pytest.raises(ValueError, match="^dir: .*holds no run to resume"):
        sheepdog.Evolution.resume(tmp_path / "empty")


@pytest.mark.parametrize(
    "flag, name, dimensions, extra, options",
    [
        ("training", "mhom-rt-easy", 0, [], {}),
        ("training", "mhom-rtp-easy", 0, ["--per-trial"], dict(per_trial=True)),
        (
            "training",
            "mhom-rt-easy",
            0,
            ["--objective", "worst-0.34", "--training-trials", "4"],
            dict(objective="worst-0.34", training_trials=4),
        ),
        ("qed", "mhom-qed-easy", 3, [], {}),
    ],
)
def test_training_and_qed_make_the_runs_evolve_makes(
    tmp_path, cli, flag, name, dimensions, extra, options
):
    environments = Path(__file__).resolve().parents[2] / "scenes" / "environments.ron"
    flags = dict(population=6, generations=3, seed=4)
    theirs = tmp_path / "evolve"
    args = ["evolve", "--scene", "easy", "--algorithm", "mhom", f"--{flag}", environments]
    args += [a for k, v in flags.items() for a in (f"--{k}", v)]
    cli(*args, *extra, "--quiet", "--out", theirs)

    flags.update(options)
    evo = sheepdog.Evolution(scene="easy", algorithm="mhom", **flags, **{flag: environments})
    assert evo.name == name
    assert evo.ask().environments.shape == (6, dimensions)
    while not evo.finished:
        evo.advance()
    ours = tmp_path / "python"
    evo.save(ours)
    for f in ["experiment.ron", "archive.ron", "population.ron"]:
        assert (ours / f).read_text() == (theirs / f).read_text(), f

    # Ask, the tool's evaluation in each swarm's environments, tell: the same run again.
    told = sheepdog.Evolution(scene="easy", algorithm="mhom", **flags, **{flag: environments})
    while not told.finished:
        ask = told.ask()
        e = told.evaluate_asked()
        assert e.seeds.tolist() == ask.seeds.tolist()
        told.tell(e.fitness, e.descriptors)
    assert told.archive.equals(evo.archive)
    if flag == "qed":
        # Under QED the plain evaluation (the scene as it is) is another run's.
        plain = sheepdog.Evolution(scene="easy", algorithm="mhom", **flags, qed=environments)
        ask = plain.ask()
        e = sheepdog.evaluate(plain.scene, ask.genomes, seeds=ask.seeds)
        assert not np.array_equal(e.descriptors, plain.evaluate_asked().descriptors)


def test_evaluating_what_was_not_asked_is_refused():
    evo = sheepdog.Evolution(scene="easy", algorithm="mhom", population=4, generations=1)
    with pytest.raises(ValueError, match=r"^evaluate_asked: nothing was asked: call ask\(\) first"):
        evo.evaluate_asked()


def test_qed_on_an_ssga_is_refused_with_its_reason():
    environments = Path(__file__).resolve().parents[2] / "scenes" / "environments.ron"
    with pytest.raises(ValueError, match="qed: QED indexes an archive of elites by environment"):
        sheepdog.Evolution(scene="easy", algorithm="shom", qed=environments)
    with pytest.raises(ValueError, match="not both"):
        sheepdog.Evolution(scene="easy", algorithm="mhom", qed=environments, training=environments)


def test_every_search_is_listed_with_what_it_is():
    searches = sheepdog.algorithms()
    assert list(searches)[:8] == [
        "shom", "shet", "mhom", "mhet", "ashet", "amhet", "cma-me", "deep-grid"
    ]
    assert "CMA-ES" in searches["cma-me"]
    assert "32 individuals" in searches["deep-grid"]
