#!/usr/bin/env python3
"""Seeded fuzzing of GridFuse's inputs through the real CLI.

Each case takes a well-formed seed input (a session, a design, a world file, a CARMEN log, a ROS
bag, a scores CSV, a measures CSV, a grid CSV or a map_server image), applies a few seeded mutations, runs the
`gridfuse` command that reads it in a fresh folder, and checks the answer:

  * the exit code is one of the documented ones (0 ok, 2 usage/configuration, 3 plugin load,
    4 runtime/data) -- never a signal, a sanitizer report or a time-out;
  * an error says what it is (no bare `std::bad_alloc`, no `basic_filebuf`, no "terminate");
  * nothing is written outside the case's own folder, and the outputs stay small.

The same --seed gives the same cases. Failing inputs are kept in --keep with the command that
failed, so that each can be replayed by hand.

  scripts/fuzz.py --gridfuse build/apps/gridfuse/gridfuse --cases 200 --time 120
"""

import argparse
import math
import os
import random
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# The public logs: datasets/ (scripts/get-datasets.sh), else a copy beside the repository.
DATASETS = next((d for d in (ROOT / "datasets", ROOT.parent / "shared" / "datasets") if d.is_dir()),
                ROOT / "datasets")
OK_CODES = {0, 2, 3, 4}
BAD_TEXT = [
    re.compile(r"^error: std::bad_alloc$", re.M),
    re.compile(r"basic_filebuf"),
    re.compile(r"terminate called"),
    re.compile(r"AddressSanitizer|LeakSanitizer|runtime error:|UndefinedBehaviorSanitizer"),
]
MAX_OUTPUT_BYTES = 200 << 20

# Values that have broken parsers before: non-finite and extreme numbers, wrong types, paths.
NUMBERS = ["nan", "-nan", "inf", "-inf", ".nan", ".inf", "-.inf", "1e308", "-1e308", "1e-308",
           "1e30", "0", "-0", "-1", "1", "2147483647", "2147483648", "4294967296",
           "9223372036854775807", "18446744073709551616", "1e9", "2e9", "0.5", "-0.5", "1e-300",
           "0x7fffffff", "3.4e38"]
WORDS = ["", "x", "'../../escape'", "/abs/path", "'a b'", "{}", "[]", "[1, 2]", "~", "null",
         "true", "'\\xff\\xfe'", "!!binary AAAA", "&a x", "*a", "'" + "y" * 300 + "'"]


def mutate_text_tokens(text: str, rng: random.Random, count: int) -> str:
    """Replace numbers and words of a text file with hostile values, a few at a time."""
    # Mostly numbers (values), sometimes any word (keys, names, enum values).
    pattern = r"-?\d+(\.\d+)?(e-?\d+)?" if rng.random() < 0.8 else r"[A-Za-z_][A-Za-z0-9_.]*"
    tokens = list(re.finditer(pattern, text))
    if not tokens:
        return text
    out = text
    for m in sorted(rng.sample(tokens, min(count, len(tokens))), key=lambda m: -m.start()):
        r = rng.random()
        if r < 0.4 and re.fullmatch(r"-?\d+(\.\d+)?(e-?\d+)?", m.group()):
            # A plausible neighbour of the value: deeper code runs when validation passes.
            v = float(m.group()) * rng.choice([0.5, 2, 3, 10, -1]) + rng.choice([0, 1])
            whole = math.isfinite(v) and v == int(v) and "." not in m.group()
            choice = str(int(v)) if whole else repr(v)
        else:
            choice = rng.choice(NUMBERS if r < 0.8 else WORDS)
        out = out[: m.start()] + choice + out[m.end():]
    return out


def mutate_lines(text: str, rng: random.Random) -> str:
    lines = text.split("\n")
    if len(lines) < 2:
        return text
    i = rng.randrange(len(lines))
    op = rng.randrange(6)
    if op == 0:
        lines.insert(i, lines[rng.randrange(len(lines))])  # duplicate a line elsewhere
    elif op == 1:
        del lines[i]
    elif op == 2:
        lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]  # truncate a line
    elif op == 3:
        lines[i] = " " * rng.randrange(8) + lines[i]  # shift indentation
    elif op == 4:
        depth = rng.choice([10, 70, 600, 20000])
        lines[i] += " " + "[" * depth + "]" * depth
    else:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    return "\n".join(lines)


def mutate_bytes(data: bytes, rng: random.Random, count: int, window: int = 0) -> bytes:
    """Flip bytes, overwrite 32-bit words with extreme values, insert, delete or truncate."""
    b = bytearray(data)
    for _ in range(count):
        if not b:
            break
        span = min(len(b), window) if window else len(b)
        op = rng.randrange(5)
        at = rng.randrange(span)
        if op == 0:
            b[at] ^= 1 << rng.randrange(8)
        elif op == 1 and at + 4 <= len(b):
            word = rng.choice([0, 1, 0x7FFFFFFF, 0x80000000, 0xFFFFFFFF, len(b), len(b) + 1])
            b[at: at + 4] = word.to_bytes(4, "little")
        elif op == 2:
            b[at:at] = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 9)))
        elif op == 3:
            del b[at: at + rng.randrange(1, 64)]
        else:
            del b[rng.randrange(len(b)):]
    return bytes(b)


class Case:
    def __init__(self, name, files, args, setup=None):
        self.name = name
        self.files = files  # relative path -> bytes
        self.args = args  # command line after `gridfuse`, {dir} replaced by the case folder
        self.setup = setup


def replay_session(log: str, extra_session: str = "") -> str:
    return (
        "session: {name: replay" + extra_session + "}\n"
        "local_grid: {size_x_cm: 2000, size_y_cm: 2000, cell_cm: 5}\n"
        "global_grid: {size: auto, cell_cm: 5}\n"
        f"drivers: [{{name: log, plugin: carmen_log, params: {{file: {log}}}}}]\n"
        "logical_sensors:\n"
        "  - {name: L1, plugin: laser_endpoints, input: log/laser,\n"
        "     params: {mount_from_reading: true, stamp_radii_cm: [0], free_space: ray}}\n"
        "  - {name: L2, plugin: laser_endpoints, input: log/laser,\n"
        "     params: {stride: 3, mount_from_reading: true, free_space: ray}}\n"
        "fusion:\n"
        "  - {name: OR, plugin: vote, params: {min_votes: 1}}\n"
        "  - {name: LogOdds, plugin: log_odds, update: accumulate}\n"
        "  - {name: DS, plugin: evidential, params: {rule: pcr6}}\n"
        "  - {name: AdpWA3, plugin: adpwa, params: {performance_measure: type1, enhancement: true,\n"
        "                                           initial_weights: {L1: 1.0, L2: 1.0}}}\n"
        "outputs: {formats: [csv, pgm, png]}\n"
    )


def bag_session(bag: str) -> str:
    return (
        "session: {name: bag, end: {cycles: 5}}\n"
        "local_grid: {size_x_cm: 2000, size_y_cm: 2000, cell_cm: 5}\n"
        "global_grid: {size: auto, cell_cm: 5}\n"
        f"drivers: [{{name: bag, plugin: rosbag1, params: {{file: {bag}, scan_topic: /base_scan,"
        " odom_topic: /odom}}]\n"
        "logical_sensors: [{name: L, plugin: laser_endpoints, input: bag/laser,\n"
        "                   params: {mount_from_reading: true, free_space: ray}}]\n"
        "fusion: [{name: OR, plugin: vote, params: {min_votes: 1}}]\n"
    )


class Generator:
    """The seed inputs and how each kind of case is made from them."""

    def __init__(self, gridfuse: str):
        self.gridfuse = gridfuse
        self.lab = (ROOT / "configs/thesis_lab.yaml").read_text()
        self.world = (ROOT / "configs/worlds/thesis_lab.yaml").read_text()
        self.designs = sorted((ROOT / "configs/experiments").glob("*.yaml"))
        self.excerpt = (ROOT / "tests/data/intel_excerpt.log").read_bytes()
        bag = DATASETS / "uob_pioneer3dx_lgfloor/trace0.bag"
        self.bag = bag.read_bytes() if bag.exists() else None
        self.truth_pair = self._truth_pair()

    def _truth_pair(self):
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([self.gridfuse, "truth", str(ROOT / "configs/worlds/thesis_lab.yaml"),
                            "--out", f"{d}/t.yaml"], check=True, capture_output=True)
            subprocess.run([self.gridfuse, "truth", str(ROOT / "configs/worlds/thesis_lab.yaml"),
                            "--out", f"{d}/t.csv"], check=True, capture_output=True)
            return (Path(f"{d}/t.yaml").read_bytes(), Path(f"{d}/t.pgm").read_bytes(),
                    Path(f"{d}/t.csv").read_bytes())

    def kinds(self):
        k = ["session", "lab", "design", "world", "carmen", "scores", "measures", "grid_csv",
             "map_server"]
        if self.bag is not None:
            k.append("bag")
        return k

    def make(self, kind: str, rng: random.Random) -> Case:
        return getattr(self, "case_" + kind)(rng)

    def _text(self, text: str, rng: random.Random) -> str:
        for _ in range(rng.randint(1, 2)):
            r = rng.random()
            if r < 0.6:
                text = mutate_text_tokens(text, rng, rng.randint(1, 2))
            elif r < 0.9:
                text = mutate_lines(text, rng)
            else:
                text = mutate_bytes(text.encode("utf-8", "surrogateescape"), rng, rng.randint(1, 4)).decode("utf-8", "surrogateescape")
        return text

    def case_session(self, rng):
        s = self._text(replay_session("intel.log"), rng)
        return Case("session", {"s.yaml": s.encode("utf-8", "surrogateescape"), "intel.log": self.excerpt},
                    ["run", "{dir}/s.yaml", "--out", "{dir}/out", "--set", "session.end.cycles=6"])

    def case_lab(self, rng):
        lab = self.lab.replace("worlds/", str(ROOT / "configs/worlds") + "/")
        s = self._text(lab, rng)
        return Case("lab", {"s.yaml": s.encode("utf-8", "surrogateescape")},
                    ["run", "{dir}/s.yaml", "--out", "{dir}/out", "--set", "session.end.cycles=3"])

    def case_design(self, rng):
        d = rng.choice(self.designs)
        text = d.read_text().replace("../", str(ROOT / "configs") + "/")
        return Case("design", {"d.yaml": self._text(text, rng).encode("utf-8", "surrogateescape")},
                    ["evaluate", "{dir}/d.yaml", "--check"])

    def case_world(self, rng):
        return Case("world", {"w.yaml": self._text(self.world, rng).encode("utf-8", "surrogateescape")},
                    ["truth", "{dir}/w.yaml", "--out", "{dir}/t.csv"])

    def case_carmen(self, rng):
        text = self.excerpt.decode()
        for _ in range(rng.randint(1, 4)):
            if rng.random() < 0.6:
                lines = text.split("\n")
                i = rng.randrange(len(lines))
                lines[i] = mutate_text_tokens(lines[i], rng, rng.randint(1, 2))
                text = "\n".join(lines)
            else:
                text = mutate_lines(text, rng)
        log = text.encode()
        if rng.random() < 0.2:
            log = mutate_bytes(log, rng, rng.randint(1, 8))
        return Case("carmen", {"s.yaml": replay_session("intel.log").encode(), "intel.log": log},
                    ["run", "{dir}/s.yaml", "--out", "{dir}/out"])

    def case_bag(self, rng):
        # Most damage lands in the bag header, the first chunk and the index at the end.
        data = self.bag
        if rng.random() < 0.5:
            data = mutate_bytes(data, rng, rng.randint(1, 6), window=1 << 16)
        else:
            tail = mutate_bytes(data[-(1 << 14):], rng, rng.randint(1, 6))
            data = data[: -(1 << 14)] + tail
        return Case("bag", {"s.yaml": bag_session("t.bag").encode(), "t.bag": data},
                    ["run", "{dir}/s.yaml", "--out", "{dir}/out"])

    def case_scores(self, rng):
        rows = ["OR,AND,MOST"] + [",".join(str(rng.randint(0, 9)) for _ in range(3))
                                  for _ in range(rng.randint(1, 8))]
        text = self._text("\n".join(rows) + "\n", rng)
        return Case("scores", {"s.csv": text.encode("utf-8", "surrogateescape")},
                    ["stats", "friedman", "{dir}/s.csv", "--json"])

    def case_measures(self, rng):
        # The analysis and report of a design from a measures CSV (no sessions run).
        design = (ROOT / "configs/experiments/adpwa.yaml").read_text()
        design = design.replace("../", str(ROOT / "configs") + "/")
        rows = ["experiment,repetition,algorithm,OO,EE,OE,EO"]
        for e in "1234":
            for r in range(6):
                for a in ["AdpWA1", "AdpWA2", "AdpWA3", "AdpWA4", "AFL"]:
                    rows.append(f"{e},{r},{a}," + ",".join(f"{rng.random():.3f}" for _ in range(4)))
        text = "\n".join(rows) + "\n"
        if rng.random() < 0.8:
            text = self._text(text, rng)
        return Case("measures", {"d.yaml": design.encode(),
                                 "m.csv": text.encode("utf-8", "surrogateescape")},
                    ["evaluate", "{dir}/d.yaml", "--from-measures", "{dir}/m.csv", "--out",
                     "{dir}/out"])

    def case_grid_csv(self, rng):
        csv = self.truth_pair[2].decode()
        return Case("grid_csv", {"m.csv": self._text(csv, rng).encode("utf-8", "surrogateescape"),
                                 "t.csv": self.truth_pair[2]},
                    ["score", "{dir}/m.csv", "--truth", "{dir}/t.csv"])

    def case_map_server(self, rng):
        yaml, pgm, _ = self.truth_pair
        if rng.random() < 0.5:
            yaml = self._text(yaml.decode(), rng).encode("utf-8", "surrogateescape")
        else:
            pgm = mutate_bytes(pgm, rng, rng.randint(1, 6), window=64)
        return Case("map_server", {"t.yaml": yaml, "t.pgm": pgm}, ["truth", "{dir}/t.yaml"])


def limit_memory():
    # 4 GiB of address space (sanitizer builds reserve far more and set their own limits).
    if "ASAN_OPTIONS" not in os.environ:
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))


def tree(path: Path):
    return {p: p.stat().st_size for p in path.rglob("*") if p.is_file()}


def run_case(case: Case, gridfuse: str, work: Path, timeout: float):
    """Returns (exit code, None) when the case passed, else (code, why it failed)."""
    sandbox = work / "sandbox"
    d = sandbox / "case"
    shutil.rmtree(sandbox, ignore_errors=True)
    d.mkdir(parents=True)
    for rel, data in case.files.items():
        (d / rel).write_bytes(data)
    before = set(tree(sandbox))
    args = [gridfuse] + [a.replace("{dir}", str(d)) for a in case.args]
    try:
        p = subprocess.run(args, cwd=d, capture_output=True, timeout=timeout,
                           preexec_fn=limit_memory)
    except subprocess.TimeoutExpired:
        return None, f"no answer within {timeout:.0f} s"
    text = (p.stdout + p.stderr).decode("utf-8", "replace")
    if p.returncode not in OK_CODES:
        return p.returncode, f"exit code {p.returncode}\n{text[-4000:]}"
    for pattern in BAD_TEXT:
        if pattern.search(text):
            return p.returncode, f"unclear or unsafe answer ({pattern.pattern})\n{text[-4000:]}"
    after = tree(sandbox)
    outside = [p for p in after if p not in before and d not in p.parents]
    if outside:
        return p.returncode, "wrote outside its folder: " + ", ".join(map(str, outside))
    if sum(after.values()) > MAX_OUTPUT_BYTES:
        return p.returncode, f"wrote {sum(after.values()) >> 20} MiB"
    return p.returncode, None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--gridfuse", required=True, help="the gridfuse binary to test")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cases", type=int, default=200, help="most cases to run")
    ap.add_argument("--time", type=float, default=120, help="stop starting cases after this [s]")
    ap.add_argument("--timeout", type=float, default=30, help="per case [s]")
    ap.add_argument("--kinds", default="", help="comma-separated kinds (default: all)")
    ap.add_argument("--verbose", action="store_true", help="print every case's exit code")
    ap.add_argument("--keep", default="fuzz-failures", help="folder for failing inputs")
    a = ap.parse_args()

    a.gridfuse = str(Path(a.gridfuse).resolve())
    gen = Generator(a.gridfuse)
    kinds = a.kinds.split(",") if a.kinds else gen.kinds()
    rng = random.Random(a.seed)
    start = time.monotonic()
    counts, codes, failures = {}, {}, 0
    with tempfile.TemporaryDirectory(prefix="gridfuse-fuzz-") as work:
        for n in range(a.cases):
            if time.monotonic() - start > a.time:
                break
            kind = kinds[n % len(kinds)]
            case = gen.make(kind, random.Random(rng.getrandbits(64)))
            code, why = run_case(case, a.gridfuse, Path(work), a.timeout)
            counts[kind] = counts.get(kind, 0) + 1
            codes[code] = codes.get(code, 0) + 1
            if a.verbose:
                print(f"case {n} ({kind}): exit {code}", flush=True)
            if why:
                failures += 1
                keep = Path(a.keep) / f"{n:05d}-{kind}"
                keep.mkdir(parents=True, exist_ok=True)
                for rel, data in case.files.items():
                    (keep / rel).write_bytes(data)
                (keep / "command").write_text(" ".join(case.args).replace("{dir}", str(keep.resolve())) + "\n")
                (keep / "why").write_text(why + "\n")
                print(f"case {n} ({kind}): {why.splitlines()[0]}  -> {keep}", flush=True)
    total = sum(counts.values())
    summary = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
    answers = ", ".join(f"{c}: {v}" for c, v in sorted(codes.items(), key=lambda kv: str(kv[0])))
    print(f"fuzz: {total} cases in {time.monotonic() - start:.0f} s ({summary}); exit codes "
          f"{answers}; {failures} failed (seed {a.seed})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
