"""CMA-ME (pyribs) on the herding task, recorded as a sheepdog run.

A 9 x 9 x 9 GridArchive over the three behaviour descriptors, CMA-ME's improvement
emitters, ask and tell for a budget of trials. Weights live in [-1, 1]: solutions are
clipped to it before they are evaluated (pyribs' bounds resample out-of-range solutions
instead, which in 110 dimensions came to cost far more than the simulation). Every batch
is evaluated by
`sheepdog.Run`, which keeps the run's own archive and trial seeds and saves a run
directory, which `sheepdog replay --best --headless` then verifies.

    pip install ./python ribs==0.12.2
    python examples/pyribs_cma_me.py --scene easy --trials-budget 60000 --out runs/cma-me-easy

The thesis' budget is 60,000 trials: 20,000 evaluations of 3 trials, here 200 iterations
of 5 emitters x 20 solutions (MHOM's 200 generations of 100).
"""

import argparse
import shutil
import subprocess
import time

import numpy as np
from ribs.archives import GridArchive
from ribs.emitters import EvolutionStrategyEmitter
from ribs.schedulers import Scheduler

import sheepdog


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scene", default="easy", help="easy, medium, difficult or a scene file")
    p.add_argument("--trials-budget", type=int, default=60_000, help="trials in all")
    p.add_argument("--emitters", type=int, default=5)
    p.add_argument("--batch", type=int, default=20, help="solutions per emitter per iteration")
    p.add_argument("--sigma", type=float, default=0.2, help="CMA-ES's initial step size")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", required=True, help="the run directory to write")
    p.add_argument("--sheepdog", default=shutil.which("sheepdog"), help="the sheepdog command, to verify the run")
    args = p.parse_args()

    trials = 3
    scene = sheepdog.Scene.load(args.scene)
    dim = sheepdog.GENES
    archive = GridArchive(solution_dim=dim, dims=[9, 9, 9], ranges=[(0.0, 1.0)] * 3, seed=args.seed)
    emitters = [
        EvolutionStrategyEmitter(
            archive,
            x0=np.zeros(dim),
            sigma0=args.sigma,
            ranker="2imp",
            batch_size=args.batch,
            seed=args.seed * 1000 + k,
        )
        for k in range(args.emitters)
    ]
    scheduler = Scheduler(archive, emitters)
    run = sheepdog.Run(scene, search="pyribs-CMA-ME", seed=args.seed, trials=trials)

    per_iteration = args.emitters * args.batch
    iterations = max(1, args.trials_budget // (trials * per_iteration))
    start = time.time()
    for it in range(1, iterations + 1):
        solutions = scheduler.ask()
        e = run.evaluate(np.clip(solutions, -1, 1))
        scheduler.tell(e.fitness, e.descriptors)
        if it % 20 == 0 or it == iterations:
            s = archive.stats
            print(f"iteration {it}/{iterations}: {run.evaluations * trials} trials, "
                  f"archive {s.num_elites}, QD score {s.qd_score:.2f}, max {s.obj_max:.3f}, "
                  f"{time.time() - start:.0f} s", flush=True)
    run.save(args.out, overwrite=True)
    last = run.metrics.iloc[-1]
    print(f"saved {args.out}: {int(last.evaluations)} evaluations, archive {int(last.archive_size)}, "
          f"QD score {last.qd_score:.3f}, max fitness {last.max_fitness:.4f}")
    if args.sheepdog:
        subprocess.run([args.sheepdog, "replay", "--archive", f"{args.out}/archive.ron",
                        "--best", "--headless"], check=True)


if __name__ == "__main__":
    main()
