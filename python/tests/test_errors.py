"""Every wrong argument raises ValueError naming it; nothing panics across the boundary."""

import numpy as np
import pytest

import sheepdog

SCENE = sheepdog.Scene.load("easy")
W = np.zeros((2, sheepdog.GENES))


@pytest.mark.parametrize(
    "kwargs, argument, words",
    [
        (dict(genomes=np.zeros((2, 100))), "genomes", "has 100 columns"),
        (dict(genomes=np.zeros((0, 110))), "genomes", "holds no genome"),
        (dict(genomes=np.zeros((2, 2, 110))), "genomes", "has 3 dimensions"),
        (dict(genomes=np.full((2, 110), 1.5)), "genomes", "row 0, column 0 is 1.5"),
        (dict(genomes=np.full((2, 110), np.nan)), "genomes", "is NaN"),
        (dict(genomes=[["a"] * 110]), "genomes", "not numbers"),
        (dict(), "genomes", "give genomes, or a baseline"),
        (dict(genomes=W, controller="herder"), "controller", "not both"),
        (dict(controller="shepherd"), "controller", "no baseline called `shepherd`"),
        (dict(genomes=W, trials=0), "trials", "whole number from 1"),
        (dict(genomes=W, trials=2.5), "trials", "whole number"),
        (dict(genomes=W, seed=2**64), "seed", "whole number"),
        (dict(genomes=W, seed=-1), "seed", "whole number"),
        (dict(genomes=W, seeds=np.zeros((3, 2), np.uint64)), "seeds", "3 rows for 2 swarms"),
        (dict(genomes=W, seeds=[-4, 2]), "seeds", "not -4"),
        (dict(genomes=W, seeds=[0.5, 2]), "seeds", "whole numbers"),
        (dict(genomes=W, seeds=[[1, 2]], trials=3), "trials", "seeds gives 2 trials"),
    ],
)
def test_evaluate_names_the_argument_at_fault(kwargs, argument, words):
    with pytest.raises(ValueError, match=f"^{argument}: ") as refused:
        sheepdog.evaluate(SCENE, **kwargs)
    assert words in str(refused.value)


def test_a_scene_or_perturbation_that_does_not_exist_is_named(tmp_path):
    with pytest.raises(ValueError, match="^scene: .*neither a shipped scene"):
        sheepdog.Scene.load("hard")
    bad = tmp_path / "bad.ron"
    bad.write_text("(name: \"x\")")
    with pytest.raises(ValueError, match="^scene: .*bad.ron"):
        sheepdog.Scene.load(bad)
    with pytest.raises(ValueError, match="^perturbation: no perturbation named `gale`; there are: nominal"):
        SCENE.with_perturbation("gale")
    with pytest.raises(ValueError, match="^scene: "):
        sheepdog.evaluate("easy", W)


def test_run_and_evolution_arguments_are_checked(tmp_path):
    with pytest.raises(ValueError, match="^algorithm: "):
        sheepdog.Evolution(scene="easy", algorithm="cmaes")
    with pytest.raises(ValueError, match="^resampling: "):
        sheepdog.Evolution(scene="easy", algorithm="shom", resampling="archive")
    with pytest.raises(ValueError, match="^population: "):
        sheepdog.Evolution(scene="easy", algorithm="mhom", population=0)
    with pytest.raises(ValueError, match="^experiment: "):
        sheepdog.Evolution(scene="easy", algorithm="amhet")
    with pytest.raises(ValueError, match="^experiment: "):
        sheepdog.Evolution(tmp_path / "missing.ron")
    with pytest.raises(ValueError, match="^scene: .*under the perturbation `stop-2`"):
        sheepdog.Run(SCENE.with_perturbation("stop-2"))
    with pytest.raises(ValueError, match="^name: "):
        sheepdog.Run(SCENE, name="a b")
    with pytest.raises(ValueError, match="^seed: "):
        sheepdog.Run(SCENE, seed=-1)
    with pytest.raises(ValueError, match="^trials: must be at least 1"):
        sheepdog.Run(SCENE, trials=0)
    with pytest.raises(ValueError, match="^bins: "):
        sheepdog.Run(SCENE, bins=0)
    with pytest.raises(ValueError, match="^generations: "):
        sheepdog.Evolution(scene="easy", algorithm="mhom", generations=-3)

    evo = sheepdog.Evolution(scene="easy", algorithm="mhom", population=4, generations=2)
    with pytest.raises(ValueError, match="^tell: nothing was asked"):
        evo.tell(np.zeros(4), np.zeros((4, 3)))
    ask = evo.ask()
    with pytest.raises(ValueError, match="^fitness: has 3 values for the 4 swarms"):
        evo.tell(np.zeros(3), np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"^descriptors: has shape \(4, 2\)"):
        evo.tell(np.zeros(4), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="^tell: evaluation 1: fitness is NaN"):
        evo.tell(np.array([0.1, np.nan, 0.2, 0.3]), np.zeros((4, 3)))
    with pytest.raises(ValueError, match="^tell: evaluation 0: descriptor dog_dog is 2"):
        evo.tell(np.zeros(4), np.full((4, 3), 2.0))
    assert evo.generation == 0 and (evo.ask().genomes == ask.genomes).all(), "refusals change nothing"
    with pytest.raises(ValueError, match="^dir: nothing to save yet"):
        evo.save(tmp_path / "run")
    assert evo.tell(np.zeros(4), np.zeros((4, 3))) is True
    evo.save(tmp_path / "run")
    with pytest.raises(ValueError, match="^dir: .*already holds a run: pass overwrite=True"):
        evo.save(tmp_path / "run")

    run = sheepdog.Run(SCENE)
    run.evaluate(np.zeros((3, 110)))
    with pytest.raises(ValueError, match=r"^genomes: has shape \(4, 110\); this run's batches are \(3, 110\)"):
        run.evaluate(np.zeros((4, 110)))


def test_files_that_are_not_what_they_are_read_as_are_refused(tmp_path):
    with pytest.raises(ValueError, match="^path: "):
        sheepdog.read_archive(tmp_path / "missing.ron")
    evo = sheepdog.Evolution(scene="easy", algorithm="mhom", population=4, generations=1)
    evo.advance()
    evo.save(tmp_path / "run")
    with pytest.raises(ValueError, match="^path: .*holds a population, not an archive"):
        sheepdog.read_archive(tmp_path / "run" / "population.ron")
    damaged = tmp_path / "damaged.ron"
    damaged.write_text((tmp_path / "run" / "archive.ron").read_text().replace("fitness:", "fitnes:", 1))
    with pytest.raises(ValueError, match="^path: .*damaged.ron"):
        sheepdog.read_archive(damaged)
