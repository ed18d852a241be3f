#!/usr/bin/env python3
"""Ranks the Python rule of trust_median.py against AdpWA1 and LogOdds, as any GridFuse algorithm.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/rank_rule.py --out out/trust-median

Runs trust_median_design.yaml (faulty sensors, repeated with different seeds), writes its report
into --out and prints each algorithm's mean scores per experiment and the statistics' verdict.
"""

import argparse
import os
import sys
from collections import defaultdict
from statistics import mean

import gridfuse

HERE = os.path.dirname(os.path.abspath(__file__))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output folder (report, stats, measures)")
    ap.add_argument("--repetitions", type=int, help="repetitions per experiment (default: 6)")
    ap.add_argument("--jobs", type=int, help="parallel sessions (default: all cores)")
    args = ap.parse_args(argv)

    result = gridfuse.evaluate(os.path.join(HERE, "trust_median_design.yaml"), out=args.out,
                               repetitions=args.repetitions, jobs=args.jobs, force=True)
    stats, rows = result["stats"], result["measures"]
    scores = defaultdict(list)
    for row in rows:
        for m in stats["measures"]:
            scores[(row["experiment"], row["algorithm"], m)].append(row[m])
    print(f"{'experiment':<16}{'algorithm':<14}" + "".join(f"{m:>8}" for m in stats["measures"]))
    for e in stats["experiments"]:
        for a in stats["algorithms"]:
            cells = "".join(f"{mean(scores[(e, a, m)]):8.3f}" for m in stats["measures"])
            print(f"{e:<16}{a:<14}{cells}")
    print(stats["verdict"])
    print(f"report: {os.path.join(args.out, 'report.html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
