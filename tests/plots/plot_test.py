#!/usr/bin/env python3
"""zerog plot on every shipped scene, on batches and on a comparison of two runs: each figure
exists and is not blank, the curves it claims are drawn (read from figures.json, what the plot
script says each figure's axes hold), the report embeds them, and a folder that is not a run
fails with a clear message.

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


def figures(folder):
    """figures.json of a plot folder: file -> the figure's axes, each with its labelled curves."""
    path = os.path.join(folder, "figures.json")
    if not os.path.exists(path):
        check(False, f"{folder}: no figures.json")
        return {}
    return {f["file"]: f for f in json.load(open(path))["figures"]}


def curves(fig):
    """label -> the curve's record, over every axis of a figure (matplotlib's own, '_'-named,
    left out)."""
    return {ln["label"]: ln for ax in fig["axes"] for ln in ax["lines"] if not ln["label"].startswith("_")}


def check_figures(name, folder):
    """Every PNG is listed and drawn, every labelled curve has points, every axis draws
    something."""
    figs = figures(folder)
    pngs = sorted(os.path.basename(p) for p in glob.glob(os.path.join(folder, "*.png")))
    check(sorted(figs) == pngs, f"{name}: figures.json lists {sorted(figs)}, the folder has {pngs}")
    for f, fig in figs.items():
        for label, ln in curves(fig).items():
            check(ln["points"] >= 2, f"{name}: {f}: curve '{label}' is in the legend but not drawn")
        for ax in fig["axes"]:
            drawn = any(ln["points"] >= 2 for ln in ax["lines"]) or ax["images"] or ax["patches"]
            check(drawn or not (ax["ylabel"] or ax["title"]), f"{name}: {f}: axis '{ax['ylabel']}' draws nothing")
    return figs


def claims(name, fig, *labels):
    """The figure draws a curve whose label holds each of labels."""
    have = curves(fig)
    for want in labels:
        check(any(want in k and have[k]["points"] >= 2 for k in have),
              f"{name}: {fig['file']}: no curve '{want}' (has {sorted(have)})")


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
    figs = check_figures(name, os.path.join(out, "plots"))
    events_path = os.path.join(out, "emulated" if mode == "both" else "", "events.jsonl")
    events = [json.loads(x) for x in open(events_path) if x.strip()]
    release = next((e["t_s"] for e in events if e.get("release")), None)
    contacts = [e for e in events if e["type"] == "contact_start"]
    ideal_path = os.path.join(out, "ideal", "events.jsonl")
    ideal_contacts = ([e for e in map(json.loads, filter(str.strip, open(ideal_path))) if e["type"] == "contact_start"]
                      if mode == "both" and os.path.exists(ideal_path) else [])
    first_contact = min(e["t_s"] for e in contacts + ideal_contacts) if contacts else None
    if name == "cage_rotation":
        check("attitude.png" in figs, "cage_rotation: no attitude figure (Fig. 8)")
        if "attitude.png" in figs:
            fig = figs["attitude.png"]
            claims(name, fig, "measured", "reference", "roll error", "pitch error", "yaw error")
            check(fig["axes"][0]["patches"] >= 6, f"{name}: attitude.png does not shade the six servo moves")
    if "cage.png" in figs and release is not None:
        # Errors against the bodies the cage emulates exist from the release, not before.
        for label, ln in curves(figs["cage.png"]).items():
            if label.startswith("vs "):
                check(ln["x_min"] is not None and ln["x_min"] >= release - 1e-6,
                      f"{name}: cage.png draws '{label}' from {ln['x_min']} s, before the release at {release} s")
    if name.startswith("capture_"):
        check("cage.png" in figs, f"{name}: no cage figure")
        check("capture.png" in figs, f"{name}: no capture figure")
        if "capture.png" in figs:
            side = "emulated " if mode == "both" else ""
            claims(name, figs["capture.png"], side + "position", side + "orientation", side + "pad 1",
                   side + "pad 2", side + "grip opening", side + "enclosed", side + "σ_min")
            if mode == "both":
                claims(name, figs["capture.png"], "ideal position", "ideal pad 1", "ideal σ_min")
    if contacts:
        check("contact.png" in figs, f"{name}: contacts but no contact figure")
        windows = [f for f in figs if f.startswith("contact_window_")]
        check(len(windows) == min(len(contacts), 6), f"{name}: {len(contacts)} contacts, {len(windows)} contact windows")
        if "contact.png" in figs:
            # Windowed around the contact, not the whole trial from the take-off.
            ln = curves(figs["contact.png"])
            first = min((v["x_min"] for v in ln.values() if v["x_min"] is not None), default=0.0)
            check(first >= first_contact - 1.0 - 1e-6, f"{name}: contact.png starts at {first} s, "
                  f"long before the first contact at {first_contact} s")
        if mode == "both" and "contact_window_1.png" in figs:
            claims(name, figs["contact_window_1.png"], "emulated |F|", "ideal |F|", "emulated |∫F dt|",
                   "ideal |∫F dt|", "emulated vx", "ideal vx", "emulated ωx", "ideal ωx")
            claims(name, figs["contact.png"], "emulated Fx", "ideal Fx")
    if mode == "both":
        check("Headline figures, emulated and ideal" in report, f"{name}: report lacks both sides' headline figures")

batch = os.path.join(work, "batch")
run("batch", os.path.join(src, "tests", "data", "sweep_small.yaml"), "--out", batch, "--quiet")
# One plot of the batch (each costs seconds): the main figures, and a metric's map and lines.
run("plot", batch, "--metric", "contact.peak_force_N")
for f in ("distributions.png",):
    png = os.path.join(batch, "plots", f)
    check(os.path.exists(png) and not_blank(png), f"batch: {f} missing or blank")
check(os.path.exists(os.path.join(batch, "plots", "report.html")), "batch: no report")
# A metric map over the two axes and over every pair (sweep_small has two axes: one pair, so the
# pair grid is left out), the envelope verdict's map, and a metric no trial has refused.
for f in ("map_contact_peak_force_N.png", "map_envelope_ok.png"):
    png = os.path.join(batch, "plots", f)
    check(os.path.exists(png) and not_blank(png), f"batch --metric: {f} missing or blank")
figs = check_figures("batch", os.path.join(batch, "plots"))
if "line_contact_peak_force_N.png" in figs:
    # One line per value of the second axis (two stiffnesses), two points each (two speeds).
    lines = curves(figs["line_contact_peak_force_N.png"])
    check(len([k for k in lines if k.startswith("contact.stiffness_N_m")]) == 2,
          f"batch: line plot not split by stiffness: {sorted(lines)}")
else:
    check(False, "batch: no line_contact_peak_force_N.png")
check("statuses.png" in figs, "batch: no statuses figure")
p = run("plot", batch, "--metric", "no.such.figure", expect=2)
check("no trial has a figure 'no.such.figure'" in p.stderr, f"unknown metric message: {p.stderr!r}")

# A capture batch: the capture time's map differs between cells (faster approaches capture sooner).
capture = os.path.join(work, "capture_batch")
run("batch", os.path.join(src, "tests", "data", "sweep_capture_small.yaml"), "--out", capture, "--quiet")
run("plot", capture, "--metric", "capture.time_s")
figs = check_figures("capture batch", os.path.join(capture, "plots"))
m = figs.get("map_capture_time_s.png")
check(m is not None and m["axes"][0]["images"][0]["distinct"] >= 2,
      f"capture batch: map_capture_time_s.png missing or one flat colour: {m}")

# Two runs compared: an overlay named by their scenes and a table side by side.
cmp_out = os.path.join(work, "comparison")
run("plot", os.path.join(work, "capture_tumble"), os.path.join(work, "capture_drift"), "--out", cmp_out)
figs = check_figures("comparison", cmp_out)
if "comparison.png" in figs:
    claims("comparison", figs["comparison.png"], "capture_tumble (both)", "capture_drift (both)")
else:
    check(False, "comparison: no comparison.png")
table = open(os.path.join(cmp_out, "comparison.md")).read() if os.path.exists(os.path.join(cmp_out, "comparison.md")) else ""
check("capture_tumble (both) | capture_drift (both)" in table and "`capture.time_s`" in table,
      f"comparison: comparison.md lacks the side-by-side table:\n{table}")
p = run("plot", os.path.join(work, "capture_tumble"), batch, expect=2)
check("only runs can be compared" in p.stderr, f"comparing a batch: {p.stderr!r}")

p = run("plot", os.path.join(src, "scenes"), expect=2)
check("is not a zerog run or batch folder" in p.stderr, f"not-a-run message: {p.stderr!r}")

print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
