"""Throughput of `slither.ray.evaluate` with 1 and with 2 single-threaded
Ray workers on one machine, in alternating rounds; prints each round's
times and the ratio 1-worker time ÷ 2-worker time.

    python crates/py/bench_ray.py --episodes 40 --rounds 4
"""

import argparse
import json
import statistics
import time

import ray

import slither.ray as slither_ray


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=40)
    ap.add_argument("--episodes-per-task", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=4)
    args = ap.parse_args()
    seconds = {1: [], 2: []}
    for _ in range(args.rounds):
        for workers in (1, 2):
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
            slither_ray.evaluate(workers, episodes_per_task=1, sizes=(3, 3))  # start the workers
            started = time.perf_counter()
            slither_ray.evaluate(args.episodes, episodes_per_task=args.episodes_per_task, seed=0)
            seconds[workers].append(time.perf_counter() - started)
            ray.shutdown()
    ratios = [a / b for a, b in zip(seconds[1], seconds[2])]
    print(json.dumps({"episodes": args.episodes, "seconds": seconds, "speedup": ratios, "median_speedup": statistics.median(ratios)}))


if __name__ == "__main__":
    main()
