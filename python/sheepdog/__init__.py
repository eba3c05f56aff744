"""The sheepdog herding simulator from Python.

- ``Scene.load("easy" | path)`` and ``.with_perturbation(name | file)``: where trials run.
- ``evaluate(scene, genomes, ...)``: fitness, descriptors and captured counts of swarms,
  every trial in parallel on all cores with the GIL released; the same bits as
  ``sheepdog evaluate --json`` for the same genome and trial seeds.
- ``Evolution(...)``: the tool's algorithms (SHOM ... AMHET) as ask and tell.
- ``Run(scene, ...)``: a search run elsewhere (pyribs, DEAP) recorded as a run of the tool,
  saved as a run directory that ``sheepdog replay``, ``export``, ``report`` and the
  workbench open.
- ``read_archive(path)``, ``read_population(path)``: run files as pandas data frames with
  the columns of ``sheepdog export --csv``.

Every wrong argument raises ``ValueError`` naming it.
"""

from __future__ import annotations

import io
import os
import re
from dataclasses import dataclass
from typing import Optional, Union

import numpy as np
import pandas as pd

from . import _sheepdog
from ._sheepdog import GENES, SIMULATION_VERSION, Scene

__all__ = [
    "GENES",
    "SIMULATION_VERSION",
    "Scene",
    "Evaluation",
    "Ask",
    "evaluate",
    "Evolution",
    "Run",
    "read_archive",
    "read_population",
    "benchmark_weights",
    "algorithms",
]

PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True)
class Evaluation:
    """What evaluating n swarms on `trials` trials each gave."""

    fitness: np.ndarray
    """(n,) mean captured fraction over the trials, in [0, 1]."""
    descriptors: np.ndarray
    """(n, 3) mean behaviour descriptors dog_dog, dog_sheep, dog_pen, in [0, 1]."""
    captured: np.ndarray
    """(n, trials) sheep captured in each trial."""
    seeds: np.ndarray
    """(n, trials) the trial seeds, uint64: what replays each trial."""


@dataclass(frozen=True)
class Ask:
    """What a generation of ``Evolution`` asks to have evaluated."""

    generation: int
    genomes: np.ndarray
    """(n, 110 x controllers) each swarm's controllers: what ``evaluate`` takes."""
    seeds: np.ndarray
    """(n, trials) uint64 trial seeds each swarm is to be evaluated on."""
    reevaluation: bool
    """True when it re-samples archived elites rather than new offspring."""
    environments: np.ndarray
    """(n, dimensions) under QED the levels of the environment every trial of swarm i
    runs in; (n, 0) otherwise. ``advance`` runs each swarm where its training puts it."""


def _evaluation(d: dict) -> Evaluation:
    return Evaluation(d["fitness"], d["descriptors"], d["captured"], d["seeds"])


_AS_UINT64 = "pass Python ints, or a numpy array of dtype uint64 (np.array(seeds, dtype=np.uint64))"


def _seeds_from_ints(value, name: str):
    """Python ints (the seeds of `sheepdog evaluate --json`, say) as uint64, exactly.

    numpy turns a list that mixes ints below and above 2**63 into float64, which would lose
    the low bits of a seed; the ints are checked and converted one by one instead. Returns
    None when `value` is not a list of ints, for the general path to judge."""
    if isinstance(value, np.ndarray):
        return None
    try:
        a = np.asarray(value, dtype=object)
    except Exception:  # a ragged list, say: the general path names it
        return None
    flat = a.ravel().tolist()
    if not flat or not all(isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_)) for v in flat):
        return None
    bad = next((v for v in flat if not 0 <= int(v) <= 2**64 - 1), None)
    if bad is not None:
        raise ValueError(f"{name}: seeds are whole numbers from 0 to 2**64 - 1, not {bad}")
    return np.array([int(v) for v in flat], dtype=np.uint64).reshape(a.shape)


def _array(value, name: str, dtype, ndim: int) -> np.ndarray:
    exact = _seeds_from_ints(value, name) if np.dtype(dtype) == np.uint64 else None
    try:
        a = exact if exact is not None else np.asarray(value)
    except Exception as e:  # a ragged list, say
        raise ValueError(f"{name}: not an array of numbers: {e}") from None
    if a.ndim == ndim - 1 and ndim == 2:
        a = a.reshape(1, -1)
    if a.ndim != ndim:
        raise ValueError(f"{name}: has {a.ndim} dimensions, and {ndim} are needed")
    if a.dtype == object or not (
        np.issubdtype(a.dtype, np.number) or np.issubdtype(a.dtype, np.bool_)
    ):
        raise ValueError(f"{name}: holds {a.dtype} values, not numbers")
    if np.dtype(dtype) == np.uint64 and a.dtype != np.uint64:
        if not np.issubdtype(a.dtype, np.integer):
            raise ValueError(f"{name}: seeds are whole numbers, not {a.dtype}: {_AS_UINT64}")
        if a.size and a.min() < 0:
            raise ValueError(f"{name}: seeds are whole numbers from 0 to 2**64 - 1, not {a.min()}")
    return np.ascontiguousarray(a, dtype=dtype)


def _whole(value, name: str, low: int = 0, high: int = 2**64 - 1):
    """`value` as an int in [low, high], or a ValueError naming it; None stays None."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= value <= high:
        raise ValueError(f"{name}: must be a whole number from {low} to {high}, not {value!r}")
    return int(value)


def evaluate(
    scene: Scene,
    genomes=None,
    trials: Optional[int] = None,
    seed: int = 1,
    seeds=None,
    controller: Optional[str] = None,
    baselines: Optional[PathLike] = None,
) -> Evaluation:
    """Evaluates swarms on `scene`, every trial in parallel.

    genomes: (n, 110) weights in [-1, 1], one controller every dog runs, or
        (n, 110 x dogs), one per dog; or None with `controller`.
    trials: trials per swarm [default 3, or the columns of `seeds`].
    seed: master seed; swarm i's trial t runs on the seed (0, i, t) derived from it, so
        swarm 0 gets exactly the seeds of ``sheepdog evaluate --seed``.
    seeds: (n, trials) or (trials,) explicit uint64 trial seeds instead.
    controller: a hand-designed baseline, "herder" or "strombom", instead of genomes.
    baselines: the baselines file for `controller` [default: the shipped one].
    """
    if not isinstance(scene, Scene):
        raise ValueError("scene: give a sheepdog.Scene (Scene.load(\"easy\"))")
    if genomes is not None:
        genomes = _array(genomes, "genomes", np.float64, 2)
    n = 1 if genomes is None else genomes.shape[0]
    if seeds is not None:
        seeds = _array(seeds, "seeds", np.uint64, 2)
        if seeds.shape[0] == 1 and n > 1:
            seeds = np.ascontiguousarray(np.repeat(seeds, n, axis=0))
    trials = _whole(trials, "trials", 1, 2**32 - 1)
    seed = _whole(seed, "seed")
    d = _sheepdog.evaluate(
        scene,
        genomes,
        trials,
        seed,
        seeds,
        controller,
        None if baselines is None else os.fspath(baselines),
    )
    return _evaluation(d)


# pandas 3 parses floats to the nearest double by default and deprecates asking for it.
_EXACT = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}


def _read_csv(csv: bytes, **options) -> pd.DataFrame:
    return pd.read_csv(io.BytesIO(csv), **options, **_EXACT)


def _frame(csv: bytes) -> pd.DataFrame:
    """A CSV of ``sheepdog export`` as a data frame, every value exactly as written: floats
    round-trip, seeds (which may pass 2**63) are uint64, padding seeds of a re-sampled
    archive's shorter rows are <NA>."""
    header = csv.split(b"\n", 1)[0].decode().split(",")
    dtypes = {}
    for c in header:
        if c.startswith("seed_"):
            dtypes[c] = "UInt64"
        elif c.startswith("cell_") or c == "individual" or re.fullmatch(r"dog\d+", c):
            dtypes[c] = "int64"
        else:
            dtypes[c] = "float64"
    frame = _read_csv(csv, dtype=dtypes)
    if all(not frame[c].isna().any() for c in header if c.startswith("seed_")):
        for c in header:
            if c.startswith("seed_"):
                frame[c] = frame[c].astype("uint64")
    return frame


def read_archive(path: PathLike) -> pd.DataFrame:
    """An archive file (a run's archive.ron, a reference archive) as a data frame: one row
    per elite with the columns of ``sheepdog export --csv``."""
    return _frame(_sheepdog.export_csv(os.fspath(path), "archive"))


def read_population(path: PathLike) -> pd.DataFrame:
    """A population file (a run's population.ron) as a data frame, as ``read_archive``."""
    return _frame(_sheepdog.export_csv(os.fspath(path), "population"))


def benchmark_weights() -> np.ndarray:
    """The 110 weights ``sheepdog bench`` drives every dog with."""
    return _sheepdog.benchmark_weights()


def algorithms() -> dict[str, str]:
    """Every search `Evolution` (and ``sheepdog evolve --algorithm``) can run, by name,
    with what it is, in the study's order."""
    return dict(_sheepdog.algorithms())


class _RunFiles:
    """What Evolution and Run share: a run's counts, metrics, archive, and saving it."""

    _native: object

    @property
    def generation(self) -> int:
        """Generations done (Run: batches evaluated); 0 before the first."""
        return self._native.generation

    @property
    def evaluations(self) -> int:
        return self._native.evaluations

    @property
    def metrics(self) -> pd.DataFrame:
        """One row per generation done, the columns of the run's metrics.csv."""
        return _read_csv(self._native.metrics_csv())

    @property
    def archive(self) -> pd.DataFrame:
        """The archive now (SSGA: the population's projection), as ``read_archive``."""
        return _frame(self._native.archive_csv())

    def save(self, dir: PathLike, overwrite: bool = False) -> None:
        """Writes the run as ``sheepdog evolve --out dir`` does (finished: with its final
        archive.ron and population.ron); refuses to replace another run unless
        `overwrite`."""
        self._native.save(os.fspath(dir), overwrite)


class Evolution(_RunFiles):
    """One of the tool's algorithms, driven as ask and tell.

        evo = sheepdog.Evolution(scene="easy", algorithm="mhom", generations=20)
        while not evo.finished:
            ask = evo.ask()
            e = sheepdog.evaluate(evo.scene, ask.genomes, seeds=ask.seeds)
            evo.tell(e.fitness, e.descriptors)
        evo.save("runs/mhom")

    Give an experiment file, or `scene` (a Scene or a name) and `algorithm` (a name of
    ``sheepdog.algorithms()``) with the study's settings; `seed`, `population`,
    `generations`, `evaluations` and `resampling` change them as ``sheepdog evolve``'s
    flags do; `reference` is the reference archive ASHET and AMHET allocate from;
    `training` (randomised training) or `qed` (QED, for mhom and mhet) is an environment
    file, as ``--training`` and ``--qed`` take (docs/MODEL.md §19); `per_trial`,
    `training_trials` and `objective` ("mean" or "worst-Q") are ``--per-trial``,
    ``--training-trials`` and ``--objective``. Evaluated on the seeds
    it asks with (and, under training or QED, by ``evaluate_asked`` or ``advance``, which
    run every trial in its environment), it makes the same run as ``sheepdog evolve``, bit
    for bit.
    """

    def __init__(
        self,
        experiment: Optional[PathLike] = None,
        *,
        scene=None,
        algorithm: Optional[str] = None,
        reference: Optional[PathLike] = None,
        seed: Optional[int] = None,
        population: Optional[int] = None,
        generations: Optional[int] = None,
        evaluations: Optional[int] = None,
        resampling: Optional[str] = None,
        training: Optional[PathLike] = None,
        qed: Optional[PathLike] = None,
        per_trial: bool = False,
        training_trials: Optional[int] = None,
        objective: Optional[str] = None,
    ):
        fspath = lambda p: None if p is None else os.fspath(p)  # noqa: E731
        if scene is not None and not isinstance(scene, Scene):
            scene = os.fspath(scene)
        self._native = _sheepdog.Evolution(
            fspath(experiment),
            scene=scene,
            algorithm=algorithm,
            reference=fspath(reference),
            seed=_whole(seed, "seed"),
            population=_whole(population, "population", 0, 2**32 - 1),
            generations=_whole(generations, "generations", 0, 2**32 - 1),
            evaluations=_whole(evaluations, "evaluations"),
            resampling=resampling,
            training=fspath(training),
            qed=fspath(qed),
            per_trial=bool(per_trial),
            training_trials=_whole(training_trials, "training_trials", 0, 2**32 - 1),
            objective=objective,
        )

    @classmethod
    def resume(cls, dir: PathLike) -> "Evolution":
        """The run a directory holds (written by ``sheepdog evolve`` or ``save``), to go
        on with: every file checked as ``sheepdog evolve --resume`` checks them."""
        evolution = cls.__new__(cls)
        evolution._native = _sheepdog.Evolution.resume(os.fspath(dir))
        return evolution

    def ask(self) -> Ask:
        """What the generation under way asks to have evaluated (the same until told)."""
        d = self._native.ask()
        return Ask(
            d["generation"], d["genomes"], d["seeds"], d["reevaluation"], d["environments"]
        )

    def tell(self, fitness, descriptors) -> bool:
        """The last ask's evaluations, row i swarm i's. True once the generation is done;
        False when it asks again (to re-sample elites)."""
        return self._native.tell(
            _array(fitness, "fitness", np.float64, 1),
            _array(descriptors, "descriptors", np.float64, 2),
        )

    def evaluate_asked(self) -> Evaluation:
        """The last ask evaluated by the tool itself, as ``advance`` evaluates it: each
        swarm on its seeds and, under training or QED, every trial in the environment it
        was asked in. Nothing is told: tell these, or what you make of them (an objective
        of your own beside the run's, say), to go on."""
        return _evaluation(self._native.evaluate_asked())

    def advance(self) -> Evaluation:
        """One generation evaluated by the tool itself, as ``sheepdog evolve`` runs it."""
        return _evaluation(self._native.advance())

    @property
    def finished(self) -> bool:
        return self._native.finished

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def scene(self) -> Scene:
        """The scene the run evolves on."""
        return self._native.scene


class Run(_RunFiles):
    """A search run elsewhere, recorded as a run of the tool.

    Each batch given to ``evaluate`` is evaluated here on the trial seeds of the run's next
    generation and kept as MAP-Elites keeps offspring (a 9 x 9 x 9 grid by default), so
    ``save(dir)`` writes a run directory that ``sheepdog replay`` reproduces elite by elite
    and ``export``, ``report`` and the workbench open. Every batch has the first one's size.
    `search` names the search in the report's tables (1 to 16 letters, digits, -, _, .),
    where it is compared with the tool's MAP-Elites; `name` is the experiment's [default:
    the search's, lowercased, and the scene's: "cma-me-easy"].

        run = sheepdog.Run(scene, search="pyribs-CMA-ME", seed=1)
        for _ in range(iterations):
            solutions = scheduler.ask()
            e = run.evaluate(solutions)
            scheduler.tell(e.fitness, e.descriptors)
        run.save("runs/cma-me")
    """

    def __init__(self, scene: Scene, *, search: str = "outside", seed: int = 1,
                 trials: int = 3, bins: int = 9, name: Optional[str] = None):
        if not isinstance(scene, Scene):
            raise ValueError("scene: give a sheepdog.Scene (Scene.load(\"easy\"))")
        self._native = _sheepdog.Run(
            scene,
            search=search,
            seed=_whole(seed, "seed"),
            trials=_whole(trials, "trials", 0, 2**32 - 1),
            bins=_whole(bins, "bins", 0, 2**32 - 1),
            name=name,
        )

    def evaluate(self, genomes) -> Evaluation:
        """Evaluates a batch (n, 110) or (n, 110 x dogs) as the next generation."""
        return _evaluation(self._native.evaluate(_array(genomes, "genomes", np.float64, 2)))
