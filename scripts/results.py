#!/usr/bin/env python3
"""Regenerates the tables of docs/results.md from the runs they describe.

Every table in docs/results.md sits between `<!-- begin: NAME -->` and `<!-- end: NAME -->` and
is written by this script from the `measures.csv` / `stats.json` of the runs it names: the shipped
thesis designs at their seeds, the thesis's own raw data (docs/data/thesis-raw) analysed by the
same code, and the evidence runs that isolate each divergence (variants set with `--set`).

    scripts/results.py                       # run everything, rewrite the tables
    scripts/results.py --check               # the tables of the shipped designs and the thesis's
                                             # data must equal a regeneration (a test runs this)
    GRIDFUSE_DATA_PATH=DIR scripts/results.py --only-real   # the tables of the real-log designs
Only the standard library is used.
"""

import argparse
import csv
import json
import os
import re
import subprocess
import sys
from collections import defaultdict

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MEASURES = ["OO", "EE", "OE", "EO"]
DESIGNS = {
    "extended_framework": {"raw": "extended_framework.csv", "pair": None},
    "adpwa": {"raw": "adpwa.csv", "pair": ["AdpWA1", "AFL"]},
}
ADPWA = ["AdpWA1", "AdpWA2", "AdpWA3", "AdpWA4"]

# Evidence runs: each changes the shipped session in one respect (`--set` on the base session).
def sets_for(names, key, value):
    return [f"fusion[{n}].params.{key}={value}" for n in names]

SONAR_12 = [f"logical_sensors[{n}].params.cone_half_width_deg=12.5" for n in ("US1", "US2")]

EVIDENCE = {
    "adpwa": [
        ("shipped: exponential smoothing, first cycle ÷ Σ initial weights", []),
        ("smoothing: two_point (the prose)", sets_for(ADPWA + ["AFL"], "smoothing", "two_point")),
        ("first_cycle: same (W ≥ Avg from the start: the knife edge)",
         sets_for(ADPWA, "first_cycle", "same")),
        ("first_cycle: strict (W > Avg in the first cycle)", sets_for(ADPWA, "first_cycle", "strict")),
        ("first_cycle: same, laser weights 0.99",
         sets_for(ADPWA, "first_cycle", "same")
         + [f"fusion[{n}].params.initial_weights.{ls}=0.99" for n in ADPWA
            for ls in ("LASER1", "LASER2")]),
        ("type2_zero_error: zero (the lock)", sets_for(["AdpWA2", "AdpWA4"],
                                                      "type2_zero_error", "zero")),
        ("AFL defuzzify: area_weighted_sum (the code)", sets_for(["AFL"], "defuzzify",
                                                                 "area_weighted_sum")),
        ("sonar cones ±12.5° (a real Polaroid beam)", SONAR_12),
    ],
    "extended_framework": [
        ("shipped: AFL with exponential smoothing", []),
        ("AFL smoothing: two_point (the prose)", sets_for(["AFL"], "smoothing", "two_point")),
        ("AFL defuzzify: area_weighted_sum (the code)", sets_for(["AFL"], "defuzzify",
                                                                 "area_weighted_sum")),
        ("sonar cones ±12.5° (a real Polaroid beam)", SONAR_12),
    ],
}


def run(cmd):
    res = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if res.returncode != 0:
        sys.exit("results: failed: " + " ".join(cmd) + "\n" + res.stdout)
    return res.stdout


def evaluate(cli, design, out, jobs, extra=()):
    run([cli, "evaluate", f"configs/experiments/{design}.yaml", "--out", out, "--jobs", str(jobs),
         *extra])
    return load(out)


def load(out, all_measures=False):
    """stats.json and the mean of each (experiment, algorithm, measure) in measures.csv: the
    lab's four measures, or with all_measures every measure the design ranks."""
    with open(os.path.join(out, "stats.json")) as f:
        stats = json.load(f)
    means = defaultdict(list)
    with open(os.path.join(out, "measures.csv")) as f:
        for row in csv.DictReader(f):
            for m in stats["measures"] if all_measures else MEASURES:
                means[(row["experiment"], row["algorithm"], m)].append(float(row[m]))
    return {"stats": stats, "means": {k: sum(v) / len(v) for k, v in means.items()}}


def raw_means(design):
    means = defaultdict(list)
    with open(os.path.join(ROOT, "docs", "data", "thesis-raw", DESIGNS[design]["raw"])) as f:
        for row in csv.DictReader(f):
            for m in MEASURES:
                means[(row["experiment"], row["algorithm"], m)].append(float(row[m]))
    return {k: sum(v) / len(v) for k, v in means.items()}


def fmt(x, digits=3):
    return f"{x:.{digits}f}"


def mad(a, b, keys):
    """Mean absolute difference of two tables of means over `keys`."""
    return sum(abs(a[k] - b[k]) for k in keys) / len(keys)


def means_table(design, thesis, ours):
    stats = ours["stats"]
    algs, exps = stats["algorithms"], stats["experiments"]
    head = "| exp | algorithm | " + " | ".join(f"{m} thesis | {m} GridFuse" for m in MEASURES) + " |"
    lines = [head, "|---|---|" + "---|" * (2 * len(MEASURES))]
    for e in exps:
        for a in algs:
            cells = []
            for m in MEASURES:
                cells += [fmt(thesis[(e, a, m)]), fmt(ours["means"][(e, a, m)])]
            lines.append(f"| {e} | {a} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("Mean absolute difference to the thesis, per algorithm (all experiments and "
                 "measures): " + ", ".join(
                     f"{a} {fmt(mad(thesis, ours['means'], [(e, a, m) for e in exps for m in MEASURES]))}"
                     for a in algs) + ".")
    return "\n".join(lines)


def verdict_table(thesis_stats, ours_stats):
    def row(label, f):
        return f"| {label} | {f(thesis_stats)} | {f(ours_stats)} |"

    def tops(s):
        return ", ".join(f"{a} {n}" for a, n in s["top_subgroup_counts"].items())

    def sign(s):
        t = s["sign_test"]
        return (f"{t['best']} vs {t['second']}: {t['wins']} / {t['losses']} / {t['ties']} cases, "
                f"p = {t['p_value']:.3g}")

    def per_rep(s):
        t = s["sign_test"]["per_repetition"]
        return f"{t['wins']} / {t['losses']} / {t['ties']}, p = {t['p_value']:.3g}"

    def crit(s):
        c = s["critical_value"]
        return f"{c['value']:g} ({c['method']}, α = {c['achieved_alpha']:.3f})"

    lines = ["| | the thesis's raw data, analysed by GridFuse | GridFuse's runs |", "|---|---|---|",
             row("critical rank-sum difference", crit),
             row("top-subgroup memberships", tops),
             row("sign test (won / lost / tied cases)", sign),
             row("per repetition (for comparison only)", per_rep)]
    return "\n".join(lines)


def cases_table(thesis_stats, ours_stats):
    def cell(c, t):
        w = c["winner"]
        return f"{c['best_better']}/{c['second_better']} {w}"

    def by_key(s):
        return {(c["experiment"], c["measure"]): c for c in s["sign_test"]["cases"]}

    th, us = by_key(thesis_stats), by_key(ours_stats)
    exps = ours_stats["experiments"]
    t, u = thesis_stats["sign_test"], ours_stats["sign_test"]
    lines = [f"Repetitions won by {t['best']} / {t['second']} in the thesis's data, and by "
             f"{u['best']} / {u['second']} in GridFuse's runs, per case (→ winner):", "",
             "| exp | " + " | ".join(f"{m} thesis | {m} GridFuse" for m in MEASURES) + " |",
             "|---|" + "---|" * (2 * len(MEASURES))]
    for e in exps:
        cells = []
        for m in MEASURES:
            cells += [cell(th[(e, m)], t), cell(us[(e, m)], u)]
        lines.append(f"| {e} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def evidence_table(design, thesis, runs):
    base = runs[0][1]["stats"]
    algs, exps = base["algorithms"], base["experiments"]
    lines = ["| run | " + " | ".join(algs) + " | all |", "|---|" + "---|" * (len(algs) + 1)]
    for label, r in runs:
        keys_all = [(e, a, m) for e in exps for a in algs for m in MEASURES]
        cells = [fmt(mad(thesis, r["means"], [(e, a, m) for e in exps for m in MEASURES]))
                 for a in algs]
        t = r["stats"]["sign_test"]
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {fmt(mad(thesis, r['means'], keys_all))} |")
    return "\n".join(lines)


def knife_edge_table(thesis, runs):
    """AdpWA1 in the experiments with a full laser, by first-cycle rule."""
    lines = ["| AdpWA1 | " + " | ".join(f"exp {e} {m}" for e in ("1", "2") for m in ("OO", "EE"))
             + " |", "|---|---|---|---|---|",
             "| thesis (Appendix XII) | " +
             " | ".join(fmt(thesis[(e, "AdpWA1", m)]) for e in ("1", "2") for m in ("OO", "EE")) +
             " |"]
    for label, r in runs:
        if label.startswith("shipped") or label.startswith("first_cycle"):
            lines.append(f"| {label} | " + " | ".join(
                fmt(r["means"][(e, "AdpWA1", m)]) for e in ("1", "2") for m in ("OO", "EE")) + " |")
    return "\n".join(lines)


def repetitions_table(ours, more, reps):
    s = ours["stats"]
    lines = ["| measure | largest SD | Δ | repetitions needed | enough with " +
             str(s["repetitions"]) + "? |", "|---|---|---|---|---|"]
    for m, r in s["repetitions_needed"].items():
        lines.append(f"| {m} | {r['max_sd']:.3g} | {r['delta']:.3g} | {r['needed']} | "
                     f"{'yes' if r['enough'] else 'no'} |")
    if more is not None:
        t, o = more["stats"]["sign_test"], ours["stats"]["sign_test"]
        lines += ["", f"With {reps} repetitions: top-subgroup memberships " +
                  ", ".join(f"{a} {n}" for a, n in more["stats"]["top_subgroup_counts"].items()) +
                  f"; sign test {t['best']} vs {t['second']}: {t['wins']} / {t['losses']} / "
                  f"{t['ties']} cases, p = {t['p_value']:.3g} (with {s['repetitions']}: "
                  f"{o['best']} vs {o['second']}, {o['wins']} / {o['losses']} / {o['ties']}, "
                  f"p = {o['p_value']:.3g})."]
    return "\n".join(lines)


def sonar_table(cli, work):
    """How often the two sonar tables (US1, US2) disagree in the thesis session, per cone."""
    lines = ["| sonar logical sensors' cone | cycles | cells marked by US1 per cycle | "
             "cells where US1 and US2 differ per cycle | in the global maps |",
             "|---|---|---|---|---|"]
    for cone in ("5", "12.5"):
        out = os.path.join(work, f"sonar-{cone}")
        run([cli, "run", "configs/thesis_lab.yaml", "--out", out, "--save-cycles",
             "--set", f"logical_sensors[US1].params.cone_half_width_deg={cone}",
             "--set", f"logical_sensors[US2].params.cone_half_width_deg={cone}"])
        def grid(p):
            with open(p) as f:
                return [[int(x) > 0 for x in row] for row in csv.reader(f)]
        cycles = sorted(os.listdir(os.path.join(out, "cycles")))
        diff = marked = 0
        for c in cycles:
            a = grid(os.path.join(out, "cycles", c, "ls_US1.csv"))
            b = grid(os.path.join(out, "cycles", c, "ls_US2.csv"))
            diff += sum(x != y for ra, rb in zip(a, b) for x, y in zip(ra, rb))
            marked += sum(x for r in a for x in r)
        ga = grid(os.path.join(out, "ls", "US1.csv"))
        gb = grid(os.path.join(out, "ls", "US2.csv"))
        gdiff = sum(x != y for ra, rb in zip(ga, gb) for x, y in zip(ra, rb))
        label = "±5° (the thesis's)" if cone == "5" else "±12.5°"
        lines.append(f"| {label} | {len(cycles)} | {marked / len(cycles):.1f} | "
                     f"{diff / len(cycles):.1f} | {gdiff} |")
    return "\n".join(lines)


def beyond_table(r):
    s = r["stats"]
    algs, exps = s["algorithms"], s["experiments"]
    lines = ["| algorithm | in the top subgroup (of " + str(len(exps) * len(MEASURES)) +
             " cases) | " + " | ".join(f"mean {m}" for m in MEASURES) + " |",
             "|---|---|" + "---|" * len(MEASURES)]
    for a in algs:
        means = [sum(r["means"][(e, a, m)] for e in exps) / len(exps) for m in MEASURES]
        lines.append(f"| {a} | {s['top_subgroup_counts'][a]} | " +
                     " | ".join(fmt(x) for x in means) + " |")
    t = s["sign_test"]
    lines += ["", f"Sign test {t['best']} vs {t['second']}: {t['wins']} / {t['losses']} / "
              f"{t['ties']} cases, p = {t['p_value']:.3g}."]
    return "\n".join(lines)


# Real logs (designs scored against withheld scans): the three held-out designs and the published
# protocol. They need the logs (scripts/get-datasets.sh; GRIDFUSE_DATA_PATH).
REAL = ["intel_heldout", "aces_heldout", "fr079_heldout"]
PROTOCOL = ["intel_published_protocol", "fr079_published_protocol"]
LOWER = {"OE", "EO", "brier", "log_loss"}


def real_table(r, measures=("cell_accuracy", "brier", "boundary_sharpness")):
    s = r["stats"]
    algs, exps = s["algorithms"], s["experiments"]
    cases = len(exps) * len(s["measures"])
    head = "| algorithm | top subgroup (of " + str(cases) + ") |"
    rule = "|---|---|"
    for m in measures:
        for e in exps:
            head += f" {m} {e} |"
            rule += "---|"
    lines = [head, rule]
    best = {}
    for m in measures:
        for e in exps:
            v = [r["means"][(e, a, m)] for a in algs]
            best[(m, e)] = (min if m in LOWER else max)(v)
    for a in algs:
        row = f"| {a} | {s['top_subgroup_counts'][a]} |"
        for m in measures:
            for e in exps:
                x = r["means"][(e, a, m)]
                row += f" **{fmt(x)}** |" if x == best[(m, e)] else f" {fmt(x)} |"
        lines.append(row)
    lines += ["", f"Verdict of the design's procedure: {s['verdict']}"]
    return "\n".join(lines)


def protocol_table(r):
    s = r["stats"]
    algs, exps = s["algorithms"], s["experiments"]
    measures = ["cell_accuracy", "boundary_sharpness", "brier"]
    lines = ["| K | " + " | ".join(f"{a} {m}" for m in measures for a in algs) + " |",
             "|---|" + "---|" * (len(measures) * len(algs))]
    for e in exps:
        lines.append(f"| {e} | " + " | ".join(fmt(r["means"][(e, a, m)], 4) for m in measures
                                             for a in algs) + " |")
    eq = [c for c in s.get("equivalence", []) if "tost" in c]
    if eq:
        lines += ["", f"{eq[0]['best']} − {eq[0]['second']}, TOST at the published margins "
                  "(mean difference [90 % CI], p):", "",
                  "| K | measure | margin | difference | p | equivalent | block bootstrap [95 % CI] |",
                  "|---|---|---|---|---|---|---|"]
        for c in eq:
            t = c["tost"]
            b = c.get("bootstrap")
            boot = f"{b['difference']:.4f} [{b['ci_low']:.4f}, {b['ci_high']:.4f}]" if b else "—"
            lines.append(f"| {c['experiment']} | {c['measure']} | ±{t['margin']:g} | "
                         f"{t['mean_difference']:.4f} [{t['ci_low']:.4f}, {t['ci_high']:.4f}] | "
                         f"{t['p_value']:.3g} | {'yes' if t['equivalent'] else 'no'} | {boot} |")
    return "\n".join(lines)


def replace_blocks(text, blocks):
    for name, body in blocks.items():
        pattern = re.compile(r"(<!-- begin: " + re.escape(name) + r" -->\n).*?(<!-- end: " +
                             re.escape(name) + r" -->)", re.S)
        if not pattern.search(text):
            sys.exit(f"results: docs/results.md has no block '{name}'")
        text = pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)
    return text


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--build", default="build")
    p.add_argument("--work", default=os.path.join("out", "results"))
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    p.add_argument("--check", action="store_true",
                   help="regenerate the shipped-design tables and compare with docs/results.md")
    p.add_argument("--max-repetitions", type=int, default=60,
                   help="cap on the repetitions run for the repetitions check (default 60)")
    p.add_argument("--real", action="store_true",
                   help="also the real-log designs (needs the logs: scripts/get-datasets.sh and "
                        "GRIDFUSE_DATA_PATH)")
    p.add_argument("--only-real", action="store_true",
                   help="only the real-log designs' tables")
    args = p.parse_args()
    if args.only_real:
        args.real = True
    cli = os.path.abspath(os.path.join(args.build, "apps", "gridfuse", "gridfuse"))
    work = os.path.abspath(args.work)
    blocks = {}
    for design, d in ([] if args.only_real else DESIGNS.items()):
        thesis_out = os.path.join(work, f"thesis-{design}")
        extra = ["--from-measures", os.path.join(ROOT, "docs", "data", "thesis-raw", d["raw"])]
        run([cli, "evaluate", f"configs/experiments/{design}.yaml", "--out", thesis_out, *extra])
        thesis_stats = load_stats(thesis_out)
        ours = evaluate(cli, design, os.path.join(work, design), args.jobs)
        thesis = raw_means(design)
        blocks[f"means-{design}"] = means_table(design, thesis, ours)
        blocks[f"verdict-{design}"] = verdict_table(thesis_stats, ours["stats"])
        blocks[f"cases-{design}"] = cases_table(thesis_stats, ours["stats"])
        if args.check:
            continue
        runs = [(label, ours if not sets else
                 evaluate(cli, design, os.path.join(work, f"{design}-v{i}"), args.jobs,
                          [x for s in sets for x in ("--set", s)]))
                for i, (label, sets) in enumerate(EVIDENCE[design])]
        blocks[f"evidence-{design}"] = evidence_table(design, thesis, runs)
        if design == "adpwa":
            blocks["knife-edge"] = knife_edge_table(thesis, runs)
        need = max(r["needed"] for r in ours["stats"]["repetitions_needed"].values())
        reps = min(max(need, ours["stats"]["repetitions"]), args.max_repetitions)
        more = None
        if reps > ours["stats"]["repetitions"]:
            more = evaluate(cli, design, os.path.join(work, f"{design}-r{reps}"), args.jobs,
                            ["--repetitions", str(reps)])
        blocks[f"repetitions-{design}"] = repetitions_table(ours, more, reps)
    if not args.check and not args.only_real:
        blocks["sonar-us1-us2"] = sonar_table(cli, work)
        beyond = evaluate(cli, "beyond", os.path.join(work, "beyond"), args.jobs)
        blocks["beyond"] = beyond_table(beyond)
    if not args.check:
        if args.real:
            for design in REAL:
                out = os.path.join(work, design)
                run([cli, "evaluate", f"configs/experiments/{design}.yaml", "--out", out,
                     "--jobs", str(args.jobs)])
                blocks[f"real-{design}"] = real_table(load(out, all_measures=True))
            for design in PROTOCOL:
                out = os.path.join(work, design)
                run([cli, "evaluate", f"configs/experiments/{design}.yaml", "--out", out,
                     "--jobs", str(args.jobs)])
                blocks[f"protocol-{design}"] = protocol_table(load(out, all_measures=True))
    path = os.path.join(ROOT, "docs", "results.md")
    with open(path) as f:
        text = f.read()
    new = replace_blocks(text, blocks)
    if args.check:
        if new != text:
            with open(os.path.join(work, "results.md"), "w") as f:
                f.write(new)
            sys.exit("results: docs/results.md differs from a regeneration (see "
                     f"{os.path.join(work, 'results.md')}; run scripts/results.py)")
        print("results: the generated tables match")
        return
    with open(path, "w") as f:
        f.write(new)
    print(f"results: wrote {len(blocks)} tables into docs/results.md")


def load_stats(out):
    with open(os.path.join(out, "stats.json")) as f:
        return json.load(f)


if __name__ == "__main__":
    main()
