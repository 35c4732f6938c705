#!/usr/bin/env python3
"""zerog plot on every shipped scene and on a batch: each figure exists and is not blank, the
report embeds them, and a folder that is not a run fails with a clear message.

Usage: plot_test.py ZEROG SOURCE_DIR WORK_DIR
"""
import glob
import json
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

zerog, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def not_blank(png):
    img = mpimg.imread(png)[:, :, :3]
    # A blank figure is one colour; a plot has axes, text and curves: many colours, and some
    # pixels far from white.
    colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    return colours > 20 and (img.min(axis=2) < 0.5).mean() > 0.002


def run(*args, expect=0):
    p = subprocess.run([zerog, *args], capture_output=True, text=True)
    check(p.returncode == expect, f"zerog {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p


for scene in sorted(glob.glob(os.path.join(src, "scenes", "*.yaml"))):
    name = os.path.splitext(os.path.basename(scene))[0]
    if name.startswith("sweep_"):
        continue
    text = open(scene).read()
    mode = "both" if ("emulate" in text or "capture_static" in text) else "emulated"
    out = os.path.join(work, name)
    run("run", scene, "--out", out, "--mode", mode)
    p = run("plot", out)
    pngs = sorted(glob.glob(os.path.join(out, "plots", "*.png")))
    check(len(pngs) >= 2, f"{name}: only {len(pngs)} figures")
    for png in pngs:
        check(not_blank(png), f"{name}: {os.path.basename(png)} is blank")
    report = open(os.path.join(out, "plots", "report.html")).read()
    check(report.count("data:image/png;base64,") == len(pngs), f"{name}: report does not embed every figure")
    check("duration_s" in report, f"{name}: report lacks the effective scene")
    if name == "cage_rotation":
        check(os.path.exists(os.path.join(out, "plots", "attitude.png")), "cage_rotation: no attitude figure (Fig. 8)")
    if name.startswith("capture_"):
        check(os.path.exists(os.path.join(out, "plots", "cage.png")), f"{name}: no cage figure")

batch = os.path.join(work, "batch")
run("batch", os.path.join(src, "tests", "data", "sweep_small.yaml"), "--out", batch, "--quiet")
run("plot", batch)
for f in ("distributions.png",):
    png = os.path.join(batch, "plots", f)
    check(os.path.exists(png) and not_blank(png), f"batch: {f} missing or blank")
check(os.path.exists(os.path.join(batch, "plots", "report.html")), "batch: no report")
# A metric map over the two axes and over every pair (sweep_small has two axes: one pair, so the
# pair grid is left out), the envelope verdict's map, and a metric no trial has refused.
run("plot", batch, "--metric", "contact.peak_force_N")
for f in ("map_contact_peak_force_N.png", "map_envelope_ok.png"):
    png = os.path.join(batch, "plots", f)
    check(os.path.exists(png) and not_blank(png), f"batch --metric: {f} missing or blank")
p = run("plot", batch, "--metric", "no.such.figure", expect=2)
check("no trial has a figure 'no.such.figure'" in p.stderr, f"unknown metric message: {p.stderr!r}")

p = run("plot", os.path.join(src, "scenes"), expect=2)
check("is not a zerog run or batch folder" in p.stderr, f"not-a-run message: {p.stderr!r}")

print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
