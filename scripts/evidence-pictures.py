#!/usr/bin/env python3
"""Regenerates the pictures of docs/evidence.md from a run of the Intel replay.

Runs `gridfuse run configs/intel_lab.yaml`, then writes compressed PNGs of the LogOdds map in its
three evidence layers (decision: occupied / free / unknown; probability; the evidential conflict
mass) and the per-cell class counts the page quotes.

Usage: scripts/evidence-pictures.py [--build build] [--out /tmp/gridfuse-evidence]
"""
import argparse
import os
import struct
import subprocess
import sys
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_pgm(path):
    data = open(path, "rb").read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[pos + 1:pos + 1 + w * h]


def read_csv(path):
    return [[float(v) for v in line.split(",")] for line in open(path) if line.strip()]


def write_png(path, w, h, grey):
    """8-bit greyscale PNG, zlib-compressed."""
    raw = b"".join(b"\x00" + grey[y * w:(y + 1) * w] for y in range(h))

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
           chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    with open(path + ".tmp", "wb") as f:
        f.write(png)
    os.replace(path + ".tmp", path)


def grid_to_grey(rows, value):
    """A CSV grid (X rows, Y columns) as a picture with X right and +Y up, like the PGMs."""
    w, h = len(rows), len(rows[0])
    out = bytearray(w * h)
    for y in range(h):
        col = h - 1 - y
        for x in range(w):
            out[y * w + x] = value(rows[x][col])
    return w, h, bytes(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default="/tmp/gridfuse-evidence")
    args = ap.parse_args()
    cli = os.path.join(args.build, "apps", "gridfuse", "gridfuse")
    subprocess.run([cli, "run", os.path.join(ROOT, "configs", "intel_lab.yaml"), "--out", args.out],
                   check=True, stdout=subprocess.DEVNULL)
    g = os.path.join(args.out, "global")
    dest = os.path.join(ROOT, "docs", "evidence")
    os.makedirs(dest, exist_ok=True)
    w, h, px = read_pgm(os.path.join(g, "LogOdds.pgm"))
    write_png(os.path.join(dest, "intel-logodds-decision.png"), w, h, px)
    w, h, px = read_pgm(os.path.join(g, "LogOdds.probability.pgm"))
    write_png(os.path.join(dest, "intel-logodds-probability.png"), w, h, px)
    conflict = read_csv(os.path.join(g, "Evidential.conflict.csv"))
    w, h, px = grid_to_grey(conflict, lambda k: round(255 * (1 - min(max(k, 0), 1))))
    write_png(os.path.join(dest, "intel-evidential-conflict.png"), w, h, px)
    w, h, px = read_pgm(os.path.join(g, "OR.pgm"))
    write_png(os.path.join(dest, "intel-or-decision.png"), w, h, px)
    for name in ("OR", "LogOdds", "Evidential", "AdpWA1"):
        cells = read_csv(os.path.join(g, name + ".csv"))
        occ = sum(v > 0 for r in cells for v in r)
        free = sum(v == -1 for r in cells for v in r)
        unk = sum(v == 0 for r in cells for v in r)
        print(f"{name}: occupied {occ}, free {free}, unknown {unk} of {occ + free + unk} cells")
    k = [v for r in conflict for v in r]
    print(f"Evidential conflict: {sum(v > 0.05 for v in k)} cells above 0.05, max {max(k):.3f}")


if __name__ == "__main__":
    sys.exit(main())
