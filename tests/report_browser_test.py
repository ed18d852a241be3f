#!/usr/bin/env python3
"""The evaluation report as a browser shows it: runs a design, opens report.html in headless
Chromium, and checks both the document Chromium built (the plots' SVG elements, the pictures) and
the pixels of its screenshot (the plots' legend colours, the maps' cells).

Usage: report_browser_test.py --gridfuse BIN --chromium BIN --design DESIGN --work DIR
"""
import argparse
import os
import re
import shutil
import struct
import subprocess
import sys
import zlib

# Chromium as root in a sandbox-less container, without the background services a closed
# network refuses.
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars"]


def png_pixels(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA, non-interlaced PNG."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "screenshot is not a PNG"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour in (2, 6) and interlace == 0, (depth, colour, interlace)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b, c = prev[x], prev[x - channels] if x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, rows, channels


def count_colours(rows, channels, colours):
    wanted = {bytes(c): 0 for c in colours}
    for line in rows:
        for x in range(0, len(line), channels):
            key = bytes(line[x:x + 3])
            if key in wanted:
                wanted[key] += 1
    return wanted


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gridfuse", required=True)
    ap.add_argument("--chromium", required=True)
    ap.add_argument("--design", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    out = os.path.join(args.work, "eval")
    subprocess.run([args.gridfuse, "evaluate", args.design, "--out", out, "--repetitions", "2"],
                   check=True, stdout=subprocess.DEVNULL)
    report = os.path.join(out, "report.html")
    size = os.path.getsize(report)
    failures = []
    if size > 5 * 1024 * 1024:
        failures.append(f"report.html is {size} bytes, over 5 MiB")
    url = "file://" + os.path.abspath(report)
    profile = os.path.join(args.work, "profile")
    dom = subprocess.run([args.chromium, *FLAGS, f"--user-data-dir={profile}", "--dump-dom", url],
                         check=True, capture_output=True, text=True, timeout=120).stdout
    design_measures = len(re.findall(r'<svg[^>]*class="cd-diagram"', dom))
    checks = {
        "critical-difference diagrams": (design_measures, lambda n: n >= 1),
        "box plots": (len(re.findall(r'<svg[^>]*class="box-plot"', dom)),
                      lambda n: n == design_measures),
        "boxes": (len(re.findall(r'class="box"', dom)), lambda n: n >= 2 * design_measures),
        "subgroup bars or CD bars": (len(re.findall(r'class="cd-bar"', dom)),
                                     lambda n: n == design_measures),
        "map pictures": (len(re.findall(r'<img[^>]*src="data:image/png;base64,', dom)),
                         lambda n: n >= 2),
        "summary table rows (±)": (dom.count(" ± "), lambda n: n >= 2),
    }
    for what, (n, ok) in checks.items():
        print(f"DOM: {what}: {n}")
        if not ok(n):
            failures.append(f"the DOM Chromium built has {n} {what}")

    shot = os.path.join(args.work, "report.png")
    subprocess.run([args.chromium, *FLAGS, f"--user-data-dir={profile}", "--window-size=1400,7000",
                    f"--screenshot={shot}", url], check=True, capture_output=True, timeout=120)
    width, height, rows, channels = png_pixels(shot)
    # The legend swatches of the first two algorithms (solid fills) and the maps' unknown grey
    # and white-on-grey cells: present only if Chromium drew the plots and decoded the pictures.
    colours = {"first algorithm's colour": (0x1B, 0x9E, 0x77),
               "second algorithm's colour": (0xD9, 0x5F, 0x02),
               "unknown cells' grey": (205, 205, 205)}
    counts = count_colours(rows, channels, colours.values())
    for what, c in colours.items():
        n = counts[bytes(c)]
        print(f"screenshot {width}x{height}: {what} {c}: {n} px")
        if n < 50:
            failures.append(f"the screenshot has only {n} pixels of the {what}")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
