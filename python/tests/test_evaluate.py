"""`sheepdog.evaluate` gives the bits of `sheepdog evaluate --json` for the same swarm and
trial seeds: homogeneous, heterogeneous and baseline teams, perturbed and not."""

import numpy as np
import pytest

import sheepdog
from conftest import write_genome

SCENE = sheepdog.Scene.load("easy")
RNG = np.random.default_rng(26)
ONE = RNG.uniform(-1, 1, (1, sheepdog.GENES))
PER_DOG = RNG.uniform(-1, 1, (1, sheepdog.GENES * SCENE.dogs))


def same_as_cli(ours: sheepdog.Evaluation, row: int, theirs: dict):
    assert ours.fitness[row] == theirs["fitness"]
    d = theirs["descriptors"]
    assert list(ours.descriptors[row]) == [d["dog_dog"], d["dog_sheep"], d["dog_pen"]]
    assert list(ours.captured[row]) == theirs["captured"]
    assert [int(s) for s in ours.seeds[row]] == theirs["trial_seeds"]


@pytest.mark.parametrize("perturbation", [None, "stop-2", "noise-0.1", "more-sheep-5"])
@pytest.mark.parametrize("genome", ["homogeneous", "heterogeneous"])
def test_a_swarm_scores_as_the_command_line_scores_it(tmp_path, cli_json, genome, perturbation):
    weights = ONE if genome == "homogeneous" else PER_DOG
    path = write_genome(tmp_path / "genome.ron", weights[0])
    args = ["evaluate", "--scene", "easy", "--genome", path, "--seed", 11, "--trials", 2]
    scene = SCENE
    if perturbation:
        args += ["--perturbation", perturbation]
        scene = SCENE.with_perturbation(perturbation)
    theirs = cli_json(*args)
    same_as_cli(sheepdog.evaluate(scene, weights, trials=2, seed=11), 0, theirs)
    # Among other swarms, on explicit seeds, the swarm still scores the same.
    others = RNG.uniform(-1, 1, (3, weights.shape[1]))
    batch = np.vstack([others[:2], weights, others[2:]])
    seeds = np.tile(np.array(theirs["trial_seeds"], dtype=np.uint64), (4, 1))
    same_as_cli(sheepdog.evaluate(scene, batch, seeds=seeds), 2, theirs)


@pytest.mark.parametrize("perturbation", [None, "slow-dogs-0.5"])
@pytest.mark.parametrize("controller", ["herder", "strombom"])
def test_a_baseline_scores_as_the_command_line_scores_it(cli_json, controller, perturbation):
    args = ["evaluate", "--scene", "easy", "--controller", controller, "--seed", 4]
    scene = SCENE
    if perturbation:
        args += ["--perturbation", perturbation]
        scene = SCENE.with_perturbation(perturbation)
    same_as_cli(sheepdog.evaluate(scene, controller=controller, seed=4), 0, cli_json(*args))


def test_swarm_i_runs_on_the_seeds_of_swarm_0_of_another_master_seed_only_by_its_own():
    e = sheepdog.evaluate(SCENE, np.vstack([ONE, ONE]), trials=2, seed=3)
    assert e.seeds.dtype == np.uint64 and e.seeds.shape == (2, 2)
    assert len(set(e.seeds.ravel().tolist())) == 4, "every trial has its own seed"
    again = sheepdog.evaluate(SCENE, ONE, seeds=e.seeds[1])
    assert again.fitness[0] == e.fitness[1]
    assert (again.captured[0] == e.captured[1]).all()


def test_a_scene_file_and_a_perturbation_file_load(tmp_path):
    from conftest import REPO

    scene = sheepdog.Scene.load(REPO / "scenes" / "easy.ron")
    assert (scene.name, scene.dogs, scene.perturbation) == ("easy", SCENE.dogs, None)
    text = (REPO / "scenes" / "perturbations.ron").read_text()
    path = tmp_path / "mine.ron"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"^name: .* holds \d+ perturbations: name one of nominal"):
        scene.with_perturbation(path)
    assert scene.with_perturbation(path, name="stop-2").perturbation == "stop-2"

def test_seeds_as_python_ints_are_exact_above_2_to_the_63(cli_json):
    # What json.loads of `sheepdog evaluate --json` gives: Python ints, some of them past
    # 2**63, which numpy alone would make float64. Seed 11's trial seeds hold both kinds.
    theirs = cli_json("evaluate", "--scene", "easy", "--controller", "herder", "--seed", 11, "--trials", 6)
    seeds = theirs["trial_seeds"]
    assert min(seeds) < 2**63 <= max(seeds), "the seeds straddle 2**63"
    ours = sheepdog.evaluate(SCENE, controller="herder", seeds=seeds)
    same_as_cli(ours, 0, theirs)
    with pytest.raises(ValueError, match="seeds are whole numbers, not float64: pass Python ints"):
        sheepdog.evaluate(SCENE, controller="herder", seeds=[float(s) for s in seeds])
    with pytest.raises(ValueError, match="from 0 to 2\\*\\*64 - 1, not 18446744073709551616"):
        sheepdog.evaluate(SCENE, controller="herder", seeds=[2**64, 1])
