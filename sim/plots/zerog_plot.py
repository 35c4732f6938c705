#!/usr/bin/env python3
"""Figures and a one-page report from zerog's own outputs; `zerog plot DIR [--out OUT]` runs it.

A run folder (summary.json + timeseries.csv + events.jsonl, or a `--mode both` folder with
emulated/ and ideal/) gives attitude, position, servo, motor, contact and cage figures with the
capture phases shaded; a batch folder (batch.json + results.jsonl) gives a capture-rate heat map
over two axes, distributions of the main figures and fidelity against contact stiffness. Both
get a self-contained report.html (figures embedded, summary table, the effective scene).
Headless: matplotlib's Agg backend, no display needed.
"""
import argparse
import base64
import csv
import html
import io
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PHASE_COLOURS = {
    "observe": "#dddddd", "approach": "#cfe2f3", "match": "#d9ead3", "close_in": "#fff2cc",
    "grasp": "#fce5cd", "hold": "#f4cccc", "detumble": "#ead1dc", "rest": "#d0e0e3",
}


class NotAnOutput(Exception):
    pass


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise NotAnOutput(f"{path}: no data rows")
    names = rows[0]
    data = np.array([[float(x) if x not in ("", "nan") else math.nan for x in r] for r in rows[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


def read_events(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def phases(events, t_end):
    """(start, end, name) of each capture phase, from the planner's phase events."""
    spans, current, start = [], None, None
    for e in events:
        if e.get("type") in ("phase", "capture", "abort") and e.get("to") != e.get("from"):
            if current is not None:
                spans.append((start, e["t_s"], current))
            current, start = e["to"], e["t_s"]
    if current is not None and current not in ("idle", "aborted"):
        spans.append((start, t_end, current))
    return spans


def shade(ax, spans):
    for a, b, name in spans:
        ax.axvspan(a, b, color=PHASE_COLOURS.get(name, "#eeeeee"), alpha=0.6, lw=0)


def legend_phases(fig, spans):
    seen = []
    for _, _, n in spans:
        if n not in seen:
            seen.append(n)
    if seen:
        handles = [plt.Rectangle((0, 0), 1, 1, color=PHASE_COLOURS.get(n, "#eeeeee")) for n in seen]
        fig.legend(handles, seen, loc="lower center", ncol=len(seen), fontsize=7, frameon=False)


def save(fig, out, name, made):
    path = os.path.join(out, name)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    made.append(path)


def has(ts, *cols):
    return all(c in ts and np.isfinite(ts[c]).any() for c in cols)


def quat_angle_deg(ts, a, b):
    """Angle between two logged quaternion columns sets, degrees."""
    qa = np.stack([ts[a + k] for k in ("qw", "qx", "qy", "qz")], axis=1)
    qb = np.stack([ts[b + k] for k in ("qw", "qx", "qy", "qz")], axis=1)
    d = np.abs(np.sum(qa * qb, axis=1)).clip(0, 1)
    return np.degrees(2 * np.arccos(d))


def run_figures(ts, events, out, title, ideal=None):
    made = []
    t = ts["t_s"]
    spans = phases(events, t[-1])
    def tracking(keys, unit, colour, label, what, name, size, phase_legend=False):
        """One panel per key: the logged value against its reference."""
        if not has(ts, f"{keys[0]}_{unit}", f"{keys[0]}_ref_{unit}"):
            return
        fig, axes = plt.subplots(len(keys), 1, sharex=True, figsize=size)
        for ax, k in zip(axes, keys):
            shade(ax, spans)
            ax.plot(t, ts[f"{k}_ref_{unit}"], "k--", lw=1, label="reference")
            ax.plot(t, ts[f"{k}_{unit}"], colour, lw=1.2, label=label)
            ax.set_ylabel(f"{k} ({unit})")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8, loc="upper right")
        axes[-1].set_xlabel("t (s)")
        fig.suptitle(f"{title}: {what}")
        if phase_legend:
            legend_phases(fig, spans)
        save(fig, out, name, made)

    # Attitude tracking, as the paper's Fig. 8; position; servo angles.
    tracking(("roll", "pitch", "yaw"), "deg", "C0", "measured", "attitude tracking",
             "attitude.png", (8, 6), phase_legend=True)
    tracking(("x", "y", "z"), "m", "C1", "position", "position", "position.png", (8, 6))
    tracking(("servo1", "servo2"), "deg", "C2", "angle", "servo angles", "servos.png", (8, 4.5))
    if has(ts, "omega1_rad_s", "throttle1"):
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
        sat = ts.get("motor_saturated")
        for ax in axes:
            if sat is not None and np.nansum(sat) > 0:
                ax.fill_between(t, 0, 1, where=sat > 0.5, color="red", alpha=0.15,
                                transform=ax.get_xaxis_transform(), lw=0, label="saturated")
        for i in range(1, 5):
            axes[0].plot(t, ts[f"omega{i}_rad_s"], lw=1, label=f"rotor {i}")
            axes[1].plot(t, ts[f"throttle{i}"], lw=1, label=f"rotor {i}")
        axes[0].set_ylabel("Ω (rad/s)")
        axes[1].set_ylabel("throttle")
        axes[1].set_ylim(-0.05, 1.05)
        axes[0].legend(fontsize=7, ncol=5, loc="lower right")
        axes[1].set_xlabel("t (s)")
        for ax in axes:
            ax.grid(alpha=0.3)
        fig.suptitle(f"{title}: motor speeds and throttles (saturation in red)")
        save(fig, out, "motors.png", made)
    if has(ts, "fc_x_N") and np.nanmax(np.abs(ts["fc_x_N"]) + np.abs(ts["fc_y_N"]) + np.abs(ts["fc_z_N"])) > 0:
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
        shade(axes[0], spans)
        shade(axes[1], spans)
        for k, c in zip("xyz", ("C0", "C1", "C2")):
            axes[0].plot(t, ts[f"fc_{k}_N"], c, lw=1, label=f"F{k}")
            axes[1].plot(t, ts[f"cage_v{k}_m_s"], c, lw=1, label=f"v{k}")
        axes[0].set_ylabel("contact force on cage (N)")
        axes[1].set_ylabel("cage velocity (m/s)")
        axes[0].legend(fontsize=8)
        axes[1].legend(fontsize=8)
        axes[1].set_xlabel("t (s)")
        for ax in axes:
            ax.grid(alpha=0.3)
        fig.suptitle(f"{title}: contact force and the cage's velocity through contact")
        legend_phases(fig, spans)
        save(fig, out, "contact.png", made)
    if has(ts, "cage_x_m"):
        refs = []
        if has(ts, "cage_ref_x_m"):
            refs.append(("virtual body", ts, "cage_ref_"))
        if ideal is not None:
            refs.append(("ideal body", ideal, "cage_"))
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
        shade(axes[0], spans)
        shade(axes[1], spans)
        for k, c in zip("xyz", ("C0", "C1", "C2")):
            axes[0].plot(t, ts[f"cage_{k}_m"], c, lw=1.4, label=f"cage {k}")
        for j, (label, src, prefix) in enumerate(refs):
            n = min(len(t), len(src["t_s"]))
            for k, c in zip("xyz", ("C0", "C1", "C2")):
                axes[0].plot(src["t_s"][:n], src[f"{prefix}{k}_m"][:n], c, lw=1,
                             ls="--" if j == 0 else ":", label=f"{label} {k}")
            err = quat_angle_deg({**{"a" + q: ts["cage_" + q][:n] for q in ("qw", "qx", "qy", "qz")},
                                  **{"b" + q: src[prefix + q][:n] for q in ("qw", "qx", "qy", "qz")}},
                                 "a", "b")
            axes[1].plot(t[:n], err, lw=1, label=f"attitude error vs {label}")
        axes[0].set_ylabel("position (m)")
        axes[1].set_ylabel("error (deg)")
        axes[0].legend(fontsize=6, ncol=3)
        if refs:
            axes[1].legend(fontsize=8)
        axes[1].set_xlabel("t (s)")
        for ax in axes:
            ax.grid(alpha=0.3)
        fig.suptitle(f"{title}: the cage against the bodies it emulates")
        legend_phases(fig, spans)
        save(fig, out, "cage.png", made)
    return made


def flatten(j, prefix=""):
    out = {}
    for k, v in j.items():
        key = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            out.update(flatten(v, key))
        else:
            out[key] = v
    return out


def batch_figures(folder, out, axes_arg, metrics=()):
    info = json.load(open(os.path.join(folder, "batch.json")))
    rows = [json.loads(line) for line in open(os.path.join(folder, "results.jsonl")) if line.strip()]
    if not rows:
        raise NotAnOutput(f"{folder}: results.jsonl holds no trials")
    made = []
    axes = axes_arg.split(",") if axes_arg else info.get("axes", [])[:2]
    cap_key = next((k for k in ("emulated.capture.captured", "capture.captured")
                    if any(isinstance(r["figures"].get(k), bool) for r in rows)), None)

    def value(r, a):
        return json.dumps(r["params"].get(a))

    def label(text):  # compact tick labels: 3162.28, [2,2.5,3.8]
        v = json.loads(text)
        if isinstance(v, list):
            return "[" + ",".join(f"{x:g}" for x in v) + "]"
        return f"{v:g}" if isinstance(v, (int, float)) else str(v)

    def number(r, k):
        """A trial's figure k as a number (a verdict or flag as 0/1), or None."""
        v = r["figures"].get(k)
        if isinstance(v, bool):
            return float(v)
        return float(v) if isinstance(v, (int, float)) else None

    def grid_of(metric, ax_x, ax_y):
        xs = sorted({value(r, ax_x) for r in rows}, key=json.loads)
        ys = sorted({value(r, ax_y) for r in rows}, key=json.loads)
        grid = np.full((len(ys), len(xs)), np.nan)
        for i, yv in enumerate(ys):
            for j, xv in enumerate(xs):
                sel = [number(r, metric) for r in rows if value(r, ax_x) == xv and value(r, ax_y) == yv]
                sel = [v for v in sel if v is not None]
                if sel:  # the mean over the other axes and the repeats
                    grid[i, j] = sum(sel) / len(sel)
        return xs, ys, grid

    def flag(metric):
        return all(isinstance(r["figures"].get(metric), bool) for r in rows if metric in r["figures"])

    def heat(ax, metric, ax_x, ax_y, small=False):
        xs, ys, grid = grid_of(metric, ax_x, ax_y)
        is_flag = flag(metric)
        fin = grid[np.isfinite(grid)]
        vmin, vmax = (0.0, 1.0) if is_flag or fin.size == 0 else (float(fin.min()), float(fin.max()))
        im = ax.imshow(grid, origin="lower", vmin=vmin, vmax=vmax, aspect="auto",
                       cmap="RdYlGn" if is_flag else "viridis_r")
        for i in range(len(ys)):
            for j in range(len(xs)):
                if np.isfinite(grid[i, j]):
                    ax.text(j, i, f"{grid[i, j]:.2f}" if is_flag else f"{grid[i, j]:.3g}",
                            ha="center", va="center", fontsize=6 if small else 8)
        ax.set_xticks(range(len(xs)), [label(x) for x in xs], fontsize=6, rotation=20)
        ax.set_yticks(range(len(ys)), [label(y) for y in ys], fontsize=6)
        ax.set_xlabel(ax_x, fontsize=7)
        ax.set_ylabel(ax_y, fontsize=7)
        return im, is_flag

    def one_map(metric, name):
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        im, is_flag = heat(ax, metric, axes[0], axes[1])
        what = "share of trials" if is_flag else "mean"
        fig.colorbar(im, ax=ax, label=f"{metric} ({what})")
        ax.set_title(f"{info['sweep']}: {metric} over {len(rows)} trials", fontsize=10)
        fig.tight_layout()
        save(fig, out, name, made)

    def pair_maps(metric, name):
        """The metric over every pair of the sweep's axes, each cell averaged over the others."""
        names = [a for a in info.get("axes", []) if len({value(r, a) for r in rows}) > 1]
        pairs = [(names[a], names[b]) for a in range(len(names)) for b in range(a + 1, len(names))]
        if len(pairs) < 2:
            return
        cols = min(4, len(pairs))
        rows_n = (len(pairs) + cols - 1) // cols
        fig, axs = plt.subplots(rows_n, cols, figsize=(3.6 * cols, 3.0 * rows_n), squeeze=False)
        im = None
        for k, (ax_x, ax_y) in enumerate(pairs):
            im, _ = heat(axs[k // cols][k % cols], metric, ax_x, ax_y, small=True)
        for k in range(len(pairs), rows_n * cols):
            axs[k // cols][k % cols].axis("off")
        fig.suptitle(f"{info['sweep']}: {metric} over every pair of axes ({len(rows)} trials; "
                     "each cell the mean over the other axes)", fontsize=10)
        fig.tight_layout()
        if im is not None:
            fig.colorbar(im, ax=axs, shrink=0.6, label=metric)
        save(fig, out, name, made)

    if len(axes) >= 2 and cap_key:
        one_map(cap_key, "capture_rate.png")
    # The verdicts: faithful (fidelity.faithful, --mode both) and inside the vehicle's envelope.
    verdicts = [k for k in ("fidelity.faithful", "emulated.envelope.ok", "envelope.ok")
                if any(isinstance(r["figures"].get(k), bool) for r in rows)]
    for k in verdicts + [m for m in metrics if m not in verdicts]:
        if not any(number(r, k) is not None for r in rows):
            raise NotAnOutput(f"{folder}: no trial has a figure '{k}' (see results.csv's columns)")
        safe = k.replace(".", "_")
        if len(axes) >= 2:
            one_map(k, f"map_{safe}.png")
        pair_maps(k, f"pairs_{safe}.png")

    main = [k for k in ("emulated.capture.time_s", "capture.time_s", "emulated.contact.peak_force_N",
                        "contact.peak_force_N", "fidelity.trajectory_pos_err_rms_m",
                        "fidelity.delta_v_err_rel", "emulated.capture.residual_lin_vel_m_s",
                        "capture.residual_lin_vel_m_s")
            if any(isinstance(r["figures"].get(k), (int, float)) and not isinstance(r["figures"].get(k), bool)
                   for r in rows)]
    if main:
        fig, axs = plt.subplots(1, len(main), figsize=(3.2 * len(main), 3))
        axs = np.atleast_1d(axs)
        for ax, k in zip(axs, main):
            v = [r["figures"][k] for r in rows if isinstance(r["figures"].get(k), (int, float))]
            ax.hist(v, bins=min(20, max(5, len(v) // 3)), color="C0", alpha=0.8)
            ax.set_title(k, fontsize=8)
            ax.grid(alpha=0.3)
        fig.suptitle(f"{info['sweep']}: distributions of the main figures", fontsize=10)
        fig.tight_layout()
        save(fig, out, "distributions.png", made)

    fid = next((k for k in ("fidelity.trajectory_pos_err_rms_m", "fidelity.delta_v_err_rel",
                            "fidelity.pre_contact_pos_err_rms_m")
                if any(isinstance(r["figures"].get(k), (int, float)) for r in rows)), None)
    if fid and "contact.stiffness_N_m" in info.get("axes", []):
        k = [r["params"]["contact.stiffness_N_m"] for r in rows if isinstance(r["figures"].get(fid), (int, float))]
        f = [r["figures"][fid] for r in rows if isinstance(r["figures"].get(fid), (int, float))]
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.semilogx(k, f, "o", alpha=0.6)
        ax.set_xlabel("contact stiffness (N/m)")
        ax.set_ylabel(fid)
        ax.grid(alpha=0.3, which="both")
        ax.set_title(f"{info['sweep']}: fidelity against contact stiffness", fontsize=10)
        fig.tight_layout()
        save(fig, out, "fidelity_vs_stiffness.png", made)
    summary = json.load(open(os.path.join(folder, "summary.json"))) if os.path.exists(os.path.join(folder, "summary.json")) else {}
    table = {"sweep": info["sweep"], "trials": info["trials"], "finished": len(rows)}
    table.update({f"by_status.{k}": v for k, v in summary.get("by_status", {}).items()})
    table.update({f"capture_rate.{k}": v for k, v in summary.get("capture_rate", {}).items()})
    return made, table, json.dumps(info, indent=2)


def report(out, title, made, table, scene_text):
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
             "<style>body{font-family:sans-serif;max-width:980px;margin:auto}"
             "td{padding:2px 8px;border-bottom:1px solid #ddd;font-size:13px}img{max-width:100%}"
             "pre{background:#f6f6f6;padding:8px;font-size:12px;overflow:auto}</style></head><body>",
             f"<h1>{html.escape(title)}</h1><h2>Summary</h2><table>"]
    for k, v in table.items():
        if v is None:
            continue
        parts.append(f"<tr><td>{html.escape(str(k))}</td><td>{html.escape(json.dumps(v) if not isinstance(v, str) else v)}</td></tr>")
    parts.append("</table><h2>Figures</h2>")
    for p in made:
        data = base64.b64encode(open(p, "rb").read()).decode()
        parts.append(f"<p><img alt='{html.escape(os.path.basename(p))}' src='data:image/png;base64,{data}'></p>")
    parts.append(f"<h2>Effective input</h2><pre>{html.escape(scene_text)}</pre></body></html>")
    path = os.path.join(out, "report.html")
    with open(path, "w") as f:
        f.write("\n".join(parts))
    return path


def main(argv):
    ap = argparse.ArgumentParser(prog="zerog plot", description=__doc__.splitlines()[0])
    ap.add_argument("dir", help="a run folder (zerog run) or a batch folder (zerog batch)")
    ap.add_argument("--out", help="where the figures go (default: DIR/plots)")
    ap.add_argument("--axes", help="batch heat map axes, 'KEY1,KEY2' (default: the first two)")
    ap.add_argument("--metric", action="append", default=[],
                    help="a batch figure to map over the axes (a results.csv column; repeatable)")
    a = ap.parse_args(argv)
    d = a.dir
    out = a.out or os.path.join(d, "plots")
    try:
        if os.path.exists(os.path.join(d, "batch.json")) and os.path.exists(os.path.join(d, "results.jsonl")):
            os.makedirs(out, exist_ok=True)
            made, table, text = batch_figures(d, out, a.axes, a.metric)
            title = f"zerog batch {table['sweep']}"
        elif os.path.exists(os.path.join(d, "summary.json")):
            summary = json.load(open(os.path.join(d, "summary.json")))
            if os.path.exists(os.path.join(d, "emulated", "timeseries.csv")):
                run, ideal_dir = os.path.join(d, "emulated"), os.path.join(d, "ideal")
                ideal = read_csv(os.path.join(ideal_dir, "timeseries.csv")) if os.path.exists(os.path.join(ideal_dir, "timeseries.csv")) else None
            elif os.path.exists(os.path.join(d, "timeseries.csv")):
                run, ideal = d, None
            else:
                raise NotAnOutput(f"{d}: summary.json but no timeseries.csv")
            os.makedirs(out, exist_ok=True)
            ts = read_csv(os.path.join(run, "timeseries.csv"))
            title = f"{summary.get('scene', '?')} ({summary.get('mode', '?')})"
            made = run_figures(ts, read_events(os.path.join(run, "events.jsonl")), out, title, ideal)
            flat = flatten(summary)
            table = {k: v for k, v in flat.items() if not k.startswith(("emulated.", "ideal.")) and not isinstance(v, list)}
            scene_path = os.path.join(run, "scene.yaml")
            text = open(scene_path).read() if os.path.exists(scene_path) else "(no scene.yaml)"
        else:
            raise NotAnOutput(f"{d} is not a zerog run or batch folder: expected summary.json and "
                              "timeseries.csv (zerog run) or batch.json and results.jsonl (zerog batch)")
        if not made:
            raise NotAnOutput(f"{d}: nothing to plot (no columns zerog plot knows)")
        rep = report(out, title, made, table, text)
    except NotAnOutput as e:
        print(f"zerog plot: error: {e}", file=sys.stderr)
        return 2
    print(f"zerog plot: {len(made)} figures and {os.path.basename(rep)} -> {out}")
    for p in made:
        print(f"  {os.path.basename(p)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
