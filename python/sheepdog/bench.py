"""How fast ``sheepdog.evaluate`` runs from Python, against ``sheepdog bench``.

    python -m sheepdog.bench --scene easy --seconds 5 --pairs 8 --against sheepdog

evaluates, for at least `seconds`, batches of 100 swarms x 3 trials of the controller
``sheepdog bench`` drives every dog with (a generation's worth of work per call, on all
cores), and prints trials per second. With ``--against``, it alternates with
``sheepdog bench --json`` (its all-cores figure), pair by pair, and prints each pair's
ratio and their median, minimum and maximum.
"""

import argparse
import json
import statistics
import subprocess
import time

import numpy as np

import sheepdog


def measure(scene: sheepdog.Scene, seconds: float, swarms: int = 100, trials: int = 3) -> float:
    genomes = np.tile(sheepdog.benchmark_weights(), (swarms, 1))
    done = 0
    batch = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        batch += 1
        sheepdog.evaluate(scene, genomes, trials=trials, seed=batch)
        done += swarms * trials
    return done / (time.perf_counter() - start)


def against(command: str, scene: str, seconds: float) -> float:
    out = subprocess.run(
        [command, "bench", "--scene", scene, "--seconds", str(seconds), "--json"],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)["trials_per_second"]


def main():
    p = argparse.ArgumentParser(description="sheepdog.evaluate's trials per second")
    p.add_argument("--scene", default="easy")
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--pairs", type=int, default=1)
    p.add_argument("--against", help="a sheepdog command to alternate with (its bench)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args()
    if args.seconds <= 0 or args.pairs < 1:
        p.error("--seconds must be positive and --pairs at least 1")
    scene = sheepdog.Scene.load(args.scene)
    pairs = []
    for k in range(args.pairs):
        ours = measure(scene, args.seconds)
        theirs = against(args.against, args.scene, args.seconds) if args.against else None
        pairs.append((ours, theirs))
        if not args.json:
            line = f"pair {k + 1}: python {ours:.1f} trials/s"
            if theirs:
                line += f", bench {theirs:.1f} trials/s, ratio {ours / theirs:.3f}"
            print(line, flush=True)
    ratios = [o / t for o, t in pairs if t]
    if args.json:
        print(json.dumps({"scene": args.scene, "pairs": [{"python": o, "bench": t} for o, t in pairs],
                          "ratio_median": statistics.median(ratios) if ratios else None}))
    elif ratios:
        print(f"python / bench: median {statistics.median(ratios):.3f}, "
              f"min {min(ratios):.3f}, max {max(ratios):.3f} over {len(ratios)} pairs")


if __name__ == "__main__":
    main()
