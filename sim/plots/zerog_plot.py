#!/usr/bin/env python3
"""Figures and a one-page report from zerog's own outputs; `zerog plot DIR [DIR...] [--out OUT]` runs it.

A run folder (summary.json + timeseries.csv + events.jsonl, or a `--mode both` folder with
emulated/ and ideal/) gives attitude, position, servo, motor, contact, cage and capture figures
with the capture phases shaded and named, and one figure per contact episode; a batch folder
(batch.json + results.jsonl) gives heat maps and line plots of any summary figure over the
sweep's axes, the verdicts counted and distributions of the main figures; two or more run folders
give overlays and a table of their headline figures side by side. Each gets a self-contained
report.html (figures embedded, summary tables, the effective scene) and figures.json, what every
figure draws (each axis's curves and their points), which the tests read. Headless: matplotlib's
Agg backend, no display needed.
"""
import argparse
import base64
import csv
import html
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
# timeseries.csv's capture_phase codes (docs/outputs.md).
PHASE_NAMES = ("idle", "observe", "approach", "match", "close_in", "grasp", "hold", "detumble",
               "rest", "aborted")
XYZ = (("x", "C0"), ("y", "C1"), ("z", "C2"))
# A contact-window figure: from this long before an episode to this long after its end (an
# episode still open at the end of the trial, such as a hold: to this long after its start).
WINDOW_BEFORE_S, WINDOW_AFTER_S, WINDOW_OPEN_S = 0.5, 1.0, 2.0
MAX_EPISODE_FIGURES = 6
# The headline figures of a run, side by side in a --mode both report and in comparisons.
HEADLINE = ("status", "success", "capture.captured", "capture.time_s", "capture.phase",
            "capture.residual_lin_vel_m_s", "capture.residual_ang_vel_deg_s", "capture.peak_grip_N",
            "contact.count", "contact.first_s", "contact.peak_force_N", "contact.impulse_Ns",
            "contact.rebounds", "envelope.ok", "cage.pos_err_rms_m", "cage.att_err_rms_deg")
FIDELITY_HEADLINE = ("fidelity.faithful", "fidelity.trajectory_pos_err_rms_m",
                     "fidelity.trajectory_att_err_rms_deg", "fidelity.post_contact_att_err_max_deg",
                     "fidelity.peak_force_err_rel", "fidelity.impulse_err_rel",
                     "fidelity.delta_v_err_rel", "fidelity.capture_time_diff_s",
                     "fidelity.energy_injected_J")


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


def episodes(events, t_end):
    """(start, end, with, open) of each contact episode; an open one ends with the trial."""
    out, start = [], None
    for e in events:
        if e.get("type") == "contact_start":
            start = (e["t_s"], e.get("with", "?"))
        elif e.get("type") == "contact_end" and start is not None:
            out.append((start[0], e["t_s"], start[1], False))
            start = None
    if start is not None:
        out.append((start[0], t_end, start[1], True))
    return out


def release_time(events):
    """When the target was released (the script's emulate entry, or the ideal body's release)."""
    for e in events:
        if e.get("type") == "release" or (e.get("type") == "script" and e.get("release")):
            return e["t_s"]
    return None


def shade(ax, spans, names=False):
    for a, b, name in spans:
        ax.axvspan(a, b, color=PHASE_COLOURS.get(name, "#eeeeee"), alpha=0.6, lw=0)
    if names:
        lo, hi = ax.get_xlim()
        for a, b, name in spans:
            a, b = max(a, lo), min(b, hi)
            if b - a > 0.04 * (hi - lo):
                ax.text(0.5 * (a + b), 0.97, name.replace("_", "-"), transform=ax.get_xaxis_transform(),
                        ha="center", va="top", fontsize=7, color="#444444")


def shade_where(ax, spans, colour, label):
    for k, (a, b) in enumerate(spans):
        ax.axvspan(a, b, color=colour, alpha=0.25, lw=0, label=label if k == 0 else None)


def legend_phases(fig, spans):
    seen = []
    for _, _, n in spans:
        if n not in seen:
            seen.append(n)
    if seen:
        handles = [plt.Rectangle((0, 0), 1, 1, color=PHASE_COLOURS.get(n, "#eeeeee")) for n in seen]
        fig.legend(handles, seen, loc="lower center", ncol=len(seen), fontsize=7, frameon=False)


def describe(fig, name):
    """What a figure draws, from its own artists: each axis's labels, curves and their points."""
    axes = []
    for ax in fig.axes:
        lines = []
        for ln in ax.get_lines():
            x, y = (np.asarray(v, dtype=float) for v in ln.get_data())
            ok = np.isfinite(x) & np.isfinite(y)
            lines.append({"label": str(ln.get_label()), "points": int(ok.sum()),
                          "x_min": float(x[ok].min()) if ok.any() else None,
                          "x_max": float(x[ok].max()) if ok.any() else None,
                          "y_span": float(np.ptp(y[ok])) if ok.any() else None})
        images = []
        for im in ax.get_images():
            a = np.ma.filled(np.ma.masked_invalid(np.asarray(im.get_array(), dtype=float)), np.nan)
            fin = a[np.isfinite(a)]
            images.append({"shape": list(a.shape), "finite": int(fin.size),
                           "distinct": int(np.unique(np.round(fin, 9)).size)})
        axes.append({"title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
                     "lines": lines, "images": images, "patches": len(ax.patches),
                     "collections": len(ax.collections), "texts": [t.get_text() for t in ax.texts]})
    title = fig._suptitle.get_text() if fig._suptitle is not None else ""
    return {"file": name, "title": title, "axes": axes}


def layout(fig):
    """Fixed margins for the run figures (room for twin axes on the right and the phase legend
    below): tight_layout's measuring pass cost as much as drawing them."""
    h = fig.get_figheight()
    fig.subplots_adjust(left=0.11, right=0.9, top=1 - 0.75 / h, bottom=0.55 / h + 0.03, hspace=0.22)


def save(fig, out, name, made, described=None):
    path = os.path.join(out, name)
    if described is not None:
        described.append(describe(fig, name))
    fig.savefig(path, dpi=90)
    plt.close(fig)
    made.append(path)


def has(ts, *cols):
    return ts is not None and all(c in ts and np.isfinite(ts[c]).any() for c in cols)


def quat_err_deg(qa, qb):
    """Angle between two (n, 4) quaternion arrays, degrees; nan where either is undefined."""
    d = np.abs(np.sum(qa * qb, axis=1))
    with np.errstate(invalid="ignore"):
        return np.degrees(2 * np.arccos(np.clip(d, 0, 1)))


def quats(ts, prefix, n):
    return np.stack([ts[prefix + k][:n] for k in ("qw", "qx", "qy", "qz")], axis=1)


def curve(ax, x, y, *args, step=False, **kwargs):
    """A curve, only where it has points to draw (a legend entry for nothing is a false claim)."""
    ok = np.isfinite(np.asarray(x, dtype=float)) & np.isfinite(np.asarray(y, dtype=float))
    if ok.sum() < 2:
        return
    (ax.step if step else ax.plot)(x, y, *args, **({"where": "post"} if step else {}), **kwargs)


def spans_of(t, mask):
    """[(start, end)] of the runs where mask holds."""
    out, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = t[i]
        if not m and start is not None:
            out.append((start, t[i]))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def servo_moves(ts, t, after_s=0.5):
    """The servo moves of the script (outside emulate mode, where the allocator moves them), and
    the after_s that follows each: the disturbance the feedforward is about."""
    if not has(ts, "servo1_ref_deg"):
        return []
    moving = np.zeros(len(t), dtype=bool)
    for k in ("servo1_ref_deg", "servo2_ref_deg"):
        if k in ts:
            d = np.abs(np.diff(ts[k], prepend=ts[k][0]))
            moving |= np.nan_to_num(d) > 1e-6
    if "mode" in ts:
        moving &= ts["mode"] != 3
    out = []
    for a, b in spans_of(t, moving):
        b += after_s
        if out and a <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


def window_mask(t, lo, hi):
    return (t >= lo) & (t <= hi)


def norm3(ts, fmt, n=None):
    v = np.stack([ts[fmt.format(k)] for k, _ in XYZ], axis=1)
    return np.linalg.norm(v[:n], axis=1)


def sides_of(ts, ideal, events, ideal_events):
    """[(label, timeseries, events, line style)]: the emulated (or only) trial, then the ideal."""
    if ideal is None:
        return [("", ts, events, "-")]
    return [("emulated", ts, events, "-"), ("ideal", ideal, ideal_events, "--")]


def prefixed(side, text):
    return f"{side} {text}" if side else text


def run_figures(ts, events, out, title, ideal=None, ideal_events=(), described=None):
    made = []
    t = ts["t_s"]
    spans = phases(events, t[-1])
    sides = sides_of(ts, ideal, events, list(ideal_events))
    moves = servo_moves(ts, t)

    def finish(fig, axes, what, name, phase_legend=True):
        axes[-1].set_xlabel("t (s)")
        for ax in axes:
            ax.grid(alpha=0.3)
        fig.suptitle(f"{title}: {what}", fontsize=10)
        layout(fig)
        if phase_legend:
            legend_phases(fig, spans)
        save(fig, out, name, made, described)

    def tracking(keys, unit, colour, label, what, name, size, wrap=None):
        """One panel per key, the logged value against its reference, and a panel of the errors
        (drawn only where a reference exists); the script's servo moves shaded."""
        if not has(ts, f"{keys[0]}_{unit}", f"{keys[0]}_ref_{unit}"):
            return
        fig, axes = plt.subplots(len(keys) + 1, 1, sharex=True, figsize=size)
        for ax, k in zip(axes, keys):
            shade(ax, spans)
            shade_where(ax, moves, "#9e9ac8", "servo move (+0.5 s)")
            ax.plot(t, ts[f"{k}_ref_{unit}"], "k--", lw=1, label="reference")
            ax.plot(t, ts[f"{k}_{unit}"], colour, lw=1.2, label=label)
            ax.set_ylabel(f"{k} ({unit})")
        ax = axes[-1]
        shade(ax, spans)
        shade_where(ax, moves, "#9e9ac8", None)
        for k, (_, c) in zip(keys, XYZ):
            err = ts[f"{k}_{unit}"] - ts[f"{k}_ref_{unit}"]
            if wrap:
                err = (err + wrap / 2) % wrap - wrap / 2
            ax.plot(t, err, c, lw=1, label=f"{k} error")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylabel(f"error ({unit})")
        ax.legend(fontsize=7, ncol=len(keys), loc="upper right")
        axes[0].legend(fontsize=8, loc="upper right")
        finish(fig, axes, what, name)

    # Attitude tracking, as the paper's Fig. 8; position; servo angles.
    tracking(("roll", "pitch", "yaw"), "deg", "C0", "measured", "attitude tracking",
             "attitude.png", (8, 7.5), wrap=360.0)
    tracking(("x", "y", "z"), "m", "C1", "position", "position", "position.png", (8, 7.5))
    tracking(("servo1", "servo2"), "deg", "C2", "angle", "servo angles", "servos.png", (8, 6))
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
        finish(fig, axes, "motor speeds and throttles (saturation in red)", "motors.png", False)

    eps = [(lab, episodes(ev, s["t_s"][-1])) for lab, s, ev, _ in sides]
    touched = [(lab, s, st) for lab, s, ev, st in sides
               if has(s, "fc_x_N") and np.nanmax(norm3(s, "fc_{}_N")) > 0]
    if touched:
        # The whole contact, windowed: from before the first episode to after the last.
        starts = [e[0] for _, es in eps for e in es]
        ends = [e[1] for _, es in eps for e in es]
        if starts:
            lo, hi = min(starts) - 1.0, max(ends) + 1.0
        else:  # forces without episodes: where any force is
            lo, hi = t[-1], t[0]
            for _, s, _ in touched:
                on = s["t_s"][norm3(s, "fc_{}_N") > 0]
                lo, hi = min(lo, on[0] - 1.0), max(hi, on[-1] + 1.0)
        lo, hi = max(lo, t[0]), min(hi, t[-1])
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5.5))
        for ax in axes:
            shade(ax, spans)
        for lab, s, st in touched:
            m = window_mask(s["t_s"], lo, hi)
            for k, c in XYZ:
                axes[0].plot(s["t_s"][m], s[f"fc_{k}_N"][m], c, ls=st, lw=1, label=prefixed(lab, f"F{k}"))
                axes[1].plot(s["t_s"][m], 1000 * s[f"cage_v{k}_m_s"][m], c, ls=st, lw=1,
                             label=prefixed(lab, f"v{k}"))
        axes[0].set_xlim(lo, hi)
        shade(axes[0], spans, names=True)
        axes[0].set_ylabel("contact force on cage (N)")
        axes[1].set_ylabel("cage velocity (mm/s)")
        axes[0].legend(fontsize=7, ncol=2 if len(touched) > 1 else 1)
        axes[1].legend(fontsize=7, ncol=2 if len(touched) > 1 else 1)
        what = "contact force and the cage's velocity through contact"
        if len(touched) > 1:
            what += " (emulated solid, ideal dashed)"
        finish(fig, axes, what, "contact.png")
        contact_windows(sides, eps, spans, out, title, made, described)

    if has(ts, "cage_x_m") and (has(ts, "cage_ref_x_m") or ideal is not None):
        cage_figure(ts, sides, events, spans, finish)
    if has(ts, "capture_phase"):
        capture_figure(sides, spans, finish, t)
    return made


def cage_figure(ts, sides, events, spans, finish):
    """The cage against the virtual body and the ideal one, each only where it is defined: the
    virtual body from the release (its columns are nan before), the ideal body from its release."""
    t = ts["t_s"]
    refs = []
    if has(ts, "cage_ref_x_m"):
        refs.append(("virtual body", ts, "cage_ref_", "--", release_time(events)))
    if len(sides) > 1:
        ideal, ev = sides[1][1], sides[1][2]
        refs.append(("ideal body", ideal, "cage_", ":", release_time(ev) or release_time(events)))
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 6.5))
    for ax in axes:
        shade(ax, spans)
    for k, c in XYZ:
        curve(axes[0], t, ts[f"cage_{k}_m"], c, lw=1.4, label=f"cage {k}")
    for label, src, prefix, st, t_rel in refs:
        n = min(len(t), len(src["t_s"]))
        defined = np.isfinite(src[prefix + "qw"][:n])
        if t_rel is not None:
            defined &= src["t_s"][:n] >= t_rel
        for k, c in XYZ:
            curve(axes[0], src["t_s"][:n], np.where(defined, src[f"{prefix}{k}_m"][:n], np.nan), c,
                  lw=1, ls=st, label=f"{label} {k}")
        dp = np.stack([ts[f"cage_{k}_m"][:n] - src[f"{prefix}{k}_m"][:n] for k, _ in XYZ], axis=1)
        curve(axes[1], t[:n], np.where(defined, 1000 * np.linalg.norm(dp, axis=1), np.nan), lw=1,
              label=f"vs {label}")
        err = quat_err_deg(quats(ts, "cage_", n), quats(src, prefix, n))
        curve(axes[2], t[:n], np.where(defined, err, np.nan), lw=1, label=f"vs {label}")
    axes[0].set_ylabel("position (m)")
    axes[1].set_ylabel("position error (mm)")
    axes[2].set_ylabel("attitude error (deg)")
    axes[0].legend(fontsize=6, ncol=3)
    if refs:
        axes[1].legend(fontsize=8)
        axes[2].legend(fontsize=8)
    finish(fig, axes, "the cage against the bodies it emulates (errors from the release)", "cage.png")


def capture_figure(sides, spans, finish, t):
    """The capture: tool pose error, pads and grip, enclosure and contact, the arm's
    manipulability; phases shaded and named; the ideal trial dashed beside the emulated one."""
    start = spans[0][0] - 0.5 if spans else t[0]
    fig, axes = plt.subplots(5, 1, sharex=True, figsize=(8, 10))
    for ax in axes:
        shade(ax, spans)
    twins = [axes[2].twinx(), axes[3].twinx()]
    for lab, s, _, st in sides:
        m = s["t_s"] >= start
        x = s["t_s"][m]
        # The planner's tool error exists once it has a target (not while idle or aborted; a
        # zero error is one it does not compute).
        active = (s["capture_phase"][m] > 0) & (s["capture_phase"][m] < len(PHASE_NAMES) - 1)
        if has(s, "tool_err_m"):
            active &= s["tool_err_m"][m] > 0
            curve(axes[0], x, np.where(active, 1000 * s["tool_err_m"][m], np.nan), "C0", ls=st, lw=1,
                  label=prefixed(lab, "position"))
        if has(s, "tool_err_deg"):
            curve(axes[1], x, np.where(active, s["tool_err_deg"][m], np.nan), "C1", ls=st, lw=1,
                  label=prefixed(lab, "orientation"))
        for i, c in ((1, "C3"), (2, "C4")):
            if has(s, f"pad{i}_force_N"):
                curve(axes[2], x, s[f"pad{i}_force_N"][m], c, ls=st, lw=1, label=prefixed(lab, f"pad {i}"))
        if has(s, "grip_opening_m"):
            curve(twins[0], x, 1000 * s["grip_opening_m"][m], "k", ls=st, lw=0.8,
                  label=prefixed(lab, "grip opening"))
        if has(s, "fc_x_N"):
            curve(axes[3], x, norm3(s, "fc_{}_N")[m], "C3", ls=st, lw=1, label=prefixed(lab, "|F| on cage"))
        if has(s, "enclosed"):
            curve(twins[1], x, s["enclosed"][m], "C2", step=True, ls=st, lw=0.8,
                  label=prefixed(lab, "enclosed"))
        if has(s, "arm_sigma_min"):
            curve(axes[4], x, s["arm_sigma_min"][m], "C5", ls=st, lw=1, label=prefixed(lab, "σ_min"))
    axes[0].set_xlim(start, t[-1])
    shade(axes[0], spans, names=True)
    axes[0].set_ylabel("tool pos. error (mm)")
    axes[1].set_ylabel("tool att. error (deg)")
    axes[2].set_ylabel("pad force (N)")
    twins[0].set_ylabel("grip opening (mm)")
    axes[3].set_ylabel("contact force (N)")
    twins[1].set_ylabel("enclosed")
    twins[1].set_ylim(-0.05, 1.4)
    axes[4].set_ylabel("arm σ_min")
    for ax in axes[:2]:
        if ax.get_lines():
            ax.set_yscale("log")
    for ax, tw in ((axes[0], None), (axes[1], None), (axes[2], twins[0]), (axes[3], twins[1]),
                   (axes[4], None)):
        h, lab = ax.get_legend_handles_labels()
        if tw is not None:
            h2, l2 = tw.get_legend_handles_labels()
            h, lab = h + h2, lab + l2
        if h:
            ax.legend(h, lab, fontsize=6, ncol=2, loc="upper left")
    what = "capture (tool error against its target pose, pads, contact, manipulability)"
    if len(sides) > 1:
        what = "capture, emulated solid, ideal dashed"
    finish(fig, axes, what, "capture.png")


def contact_windows(sides, eps, spans, out, title, made, described):
    """One figure per contact episode: force, impulse, cage velocity and rate over a fixed window
    around it, the ideal trial's matching episode (by order) dashed beside the emulated one."""
    n = max(len(es) for _, es in eps)
    for i in range(min(n, MAX_EPISODE_FIGURES)):
        mine = [(lab, es[i]) for lab, es in eps if i < len(es)]
        lo = min(e[0] for _, e in mine) - WINDOW_BEFORE_S
        hi = max(e[0] + WINDOW_OPEN_S if e[3] else e[1] + WINDOW_AFTER_S for _, e in mine)
        fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8, 8.5))
        for ax in axes:
            shade(ax, spans)
        for lab, s, _, st in sides:
            if not has(s, "fc_x_N"):
                continue
            m = window_mask(s["t_s"], lo, hi)
            x = s["t_s"][m]
            if x.size < 2:
                continue
            f = np.stack([s[f"fc_{k}_N"][m] for k, _ in XYZ], axis=1)
            dt = np.diff(x, prepend=x[0])
            impulse = np.cumsum(f * dt[:, None], axis=0)
            axes[0].plot(x, np.linalg.norm(f, axis=1), "C3", ls=st, lw=1.2, label=prefixed(lab, "|F|"))
            axes[1].plot(x, 1000 * np.linalg.norm(impulse, axis=1), "C3", ls=st, lw=1.2,
                         label=prefixed(lab, "|∫F dt|"))
            for k, c in XYZ:
                axes[2].plot(x, 1000 * s[f"cage_v{k}_m_s"][m], c, ls=st, lw=1, label=prefixed(lab, f"v{k}"))
                axes[3].plot(x, np.degrees(s[f"cage_w{k}_rad_s"][m]), c, ls=st, lw=1,
                             label=prefixed(lab, f"ω{k}"))
        axes[0].set_xlim(lo, hi)
        shade(axes[0], spans, names=True)
        for lab, e in mine:
            for ax in axes:
                ax.axvline(e[0], color="k", lw=0.6, ls="-" if lab != "ideal" else "--")
                if not e[3]:
                    ax.axvline(e[1], color="k", lw=0.6, ls="-" if lab != "ideal" else "--")
        axes[0].set_ylabel("|F| on cage (N)")
        axes[1].set_ylabel("impulse (mN s)")
        axes[2].set_ylabel("cage velocity (mm/s)")
        axes[3].set_ylabel("cage rate (deg/s)")
        for ax in axes:
            ax.legend(fontsize=6, ncol=2, loc="upper left")
            ax.grid(alpha=0.3)
        axes[-1].set_xlabel("t (s)")
        e = mine[0][1]
        state = "held to the end" if e[3] else f"{e[1] - e[0]:.3f} s"
        both = ", emulated solid, ideal dashed" if len(sides) > 1 else ""
        fig.suptitle(f"{title}: contact {i + 1} with the {e[2]} at {e[0]:.3f} s\n({state}{both})",
                     fontsize=10)
        layout(fig)
        legend_phases(fig, spans)
        save(fig, out, f"contact_window_{i + 1}.png", made, described)


def flatten(j, prefix=""):
    out = {}
    for k, v in j.items():
        key = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            out.update(flatten(v, key))
        else:
            out[key] = v
    return out


def batch_figures(folder, out, axes_arg, metrics=(), described=None):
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

    def resolve(k):
        """A figure's key as results.csv has it: 'capture.time_s' of a --mode both batch is the
        emulated trial's, 'emulated.capture.time_s'."""
        for cand in (k, f"emulated.{k}"):
            if any(number(r, cand) is not None for r in rows):
                return cand
        raise NotAnOutput(f"{folder}: no trial has a figure '{k}' (see results.csv's columns)")

    def values_of(a):
        return sorted({value(r, a) for r in rows}, key=json.loads)

    def cell(metric, sel):
        v = [number(r, metric) for r in sel]
        return [x for x in v if x is not None]

    def grid_of(metric, ax_x, ax_y):
        xs, ys = values_of(ax_x), values_of(ax_y)
        grid = np.full((len(ys), len(xs)), np.nan)
        spread = np.full_like(grid, np.nan)
        for i, yv in enumerate(ys):
            for j, xv in enumerate(xs):
                sel = cell(metric, [r for r in rows if value(r, ax_x) == xv and value(r, ax_y) == yv])
                if sel:  # the mean over the other axes and the repeats, and their spread
                    grid[i, j] = float(np.mean(sel))
                    spread[i, j] = float(np.std(sel)) if len(sel) > 1 else np.nan
        return xs, ys, grid, spread

    def flag(metric):
        return all(isinstance(r["figures"].get(metric), bool) for r in rows if metric in r["figures"])

    def heat(ax, metric, ax_x, ax_y, small=False):
        xs, ys, grid, spread = grid_of(metric, ax_x, ax_y)
        is_flag = flag(metric)
        fin = grid[np.isfinite(grid)]
        vmin, vmax = (0.0, 1.0) if is_flag or fin.size == 0 else (float(fin.min()), float(fin.max()))
        im = ax.imshow(grid, origin="lower", vmin=vmin, vmax=vmax, aspect="auto",
                       cmap="RdYlGn" if is_flag else "viridis_r")
        for i in range(len(ys)):
            for j in range(len(xs)):
                if np.isfinite(grid[i, j]):
                    text = f"{grid[i, j]:.2f}" if is_flag else f"{grid[i, j]:.3g}"
                    if not is_flag and not small and np.isfinite(spread[i, j]):
                        text += f"\n±{spread[i, j]:.2g}"
                    ax.text(j, i, text, ha="center", va="center", fontsize=6 if small else 7)
        ax.set_xticks(range(len(xs)), [label(x) for x in xs], fontsize=6, rotation=20)
        ax.set_yticks(range(len(ys)), [label(y) for y in ys], fontsize=6)
        ax.set_xlabel(ax_x, fontsize=7)
        ax.set_ylabel(ax_y, fontsize=7)
        return im, is_flag

    def counted(metric):
        v = cell(metric, rows)
        if flag(metric):
            return f"true in {int(sum(v))} of {len(v)} trials"
        return f"{len(v)} of {len(rows)} trials have it"

    def one_map(metric, name):
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        im, is_flag = heat(ax, metric, axes[0], axes[1])
        what = "share of trials" if is_flag else "mean; ± sd over other axes, repeats"
        fig.colorbar(im, ax=ax).set_label(f"{metric}\n({what})", fontsize=8)
        ax.set_title(f"{info['sweep']}: {metric}, {counted(metric)}", fontsize=10)
        fig.tight_layout()
        save(fig, out, name, made, described)

    def line_plot(metric, name, ax_x, ax_by):
        """metric against ax_x, one line per value of ax_by: mean and sd over the other axes and
        the repeats."""
        xs = values_of(ax_x)
        numeric = all(isinstance(json.loads(x), (int, float)) for x in xs)
        pos = [json.loads(x) for x in xs] if numeric else list(range(len(xs)))
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        for c, bv in enumerate(values_of(ax_by) if ax_by else [None]):
            mean, sd = [], []
            for xv in xs:
                sel = cell(metric, [r for r in rows if value(r, ax_x) == xv
                                    and (bv is None or value(r, ax_by) == bv)])
                mean.append(np.mean(sel) if sel else np.nan)
                sd.append(np.std(sel) if len(sel) > 1 else 0.0)
            ax.plot(pos, mean, "o-", color=f"C{c % 10}", lw=1.2,
                    label=f"{ax_by} = {label(bv)}" if ax_by else metric)
            ax.errorbar(pos, mean, yerr=sd, fmt="none", ecolor=f"C{c % 10}", capsize=3, lw=1)
        if numeric and min(pos) > 0 and max(pos) / min(pos) >= 10:  # a decade or more: log
            ax.set_xscale("log")
        if not numeric:
            ax.set_xticks(pos, [label(x) for x in xs], fontsize=7)
        ax.set_xlabel(ax_x, fontsize=8)
        ax.set_ylabel(f"{metric} (mean ± sd)", fontsize=8)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
        ax.set_title(f"{info['sweep']}: {metric}, {counted(metric)}", fontsize=10)
        fig.tight_layout()
        save(fig, out, name, made, described)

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
        save(fig, out, name, made, described)

    # The verdicts counted: every status by its first word.
    words = {}
    for r in rows:
        w = str(r.get("status", "?")).split(":")[0]
        words[w] = words.get(w, 0) + 1
    fig, ax = plt.subplots(figsize=(6, 3.2))
    names = sorted(words, key=lambda w: -words[w])
    ax.bar(names, [words[w] for w in names], color=["C2" if w == "ok" else "C3" for w in names])
    for k, w in enumerate(names):
        ax.text(k, words[w], str(words[w]), ha="center", va="bottom", fontsize=8)
    ax.set_ylabel("trials")
    ax.set_title(f"{info['sweep']}: statuses of {len(rows)} trials", fontsize=10)
    fig.tight_layout()
    save(fig, out, "statuses.png", made, described)

    if len(axes) >= 2 and cap_key:
        one_map(cap_key, "capture_rate.png")
    if cap_key:  # where the two axes shown leave it flat, another pair may not
        pair_maps(cap_key, "pairs_capture_rate.png")
    # The verdicts: faithful (fidelity.faithful, --mode both) and inside the vehicle's envelope.
    verdicts = [k for k in ("fidelity.faithful", "emulated.envelope.ok", "envelope.ok")
                if any(isinstance(r["figures"].get(k), bool) for r in rows)]
    wanted = [resolve(m) for m in metrics]
    for k in verdicts + [m for m in wanted if m not in verdicts]:
        safe = k.replace(".", "_")
        if len(axes) >= 2:
            one_map(k, f"map_{safe}.png")
        if k in wanted and axes:
            line_plot(k, f"line_{safe}.png", axes[0], axes[1] if len(axes) > 1 else None)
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
        save(fig, out, "distributions.png", made, described)

    fid = next((k for k in ("fidelity.trajectory_pos_err_rms_m", "fidelity.delta_v_err_rel",
                            "fidelity.pre_contact_pos_err_rms_m")
                if any(number(r, k) is not None for r in rows)), None)
    if fid and "contact.stiffness_N_m" in info.get("axes", []):
        others = [a for a in info["axes"] if a != "contact.stiffness_N_m" and len(values_of(a)) > 1]
        line_plot(fid, "fidelity_vs_stiffness.png", "contact.stiffness_N_m", others[0] if others else None)
    summary = json.load(open(os.path.join(folder, "summary.json"))) if os.path.exists(os.path.join(folder, "summary.json")) else {}
    table = {"sweep": info["sweep"], "trials": info["trials"], "finished": len(rows)}
    table.update({f"status.{w}": n for w, n in words.items()})
    table.update({f"by_status.{k}": v for k, v in summary.get("by_status", {}).items()})
    table.update({f"capture_rate.{k}": v for k, v in summary.get("capture_rate", {}).items()})
    return made, table, json.dumps(info, indent=2)


def fmt(v):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.4g}"
    return v if isinstance(v, str) else json.dumps(v)


def report(out, title, made, tables, scene_text):
    """report.html: each table (heading, column names, rows of key and values), every figure."""
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
             "<style>body{font-family:sans-serif;max-width:980px;margin:auto}"
             "td,th{padding:2px 8px;border-bottom:1px solid #ddd;font-size:13px;text-align:left}"
             "img{max-width:100%}pre{background:#f6f6f6;padding:8px;font-size:12px;overflow:auto}"
             "</style></head><body>", f"<h1>{html.escape(title)}</h1>"]
    for heading, columns, rows in tables:
        parts.append(f"<h2>{html.escape(heading)}</h2><table>")
        if columns:
            parts.append("<tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in columns) + "</tr>")
        for key, values in rows:
            parts.append(f"<tr><td>{html.escape(str(key))}</td>"
                         + "".join(f"<td>{html.escape(fmt(v))}</td>" for v in values) + "</tr>")
        parts.append("</table>")
    parts.append("<h2>Figures</h2>")
    for p in made:
        data = base64.b64encode(open(p, "rb").read()).decode()
        parts.append(f"<p><img alt='{html.escape(os.path.basename(p))}' src='data:image/png;base64,{data}'></p>")
    parts.append(f"<h2>Effective input</h2><pre>{html.escape(scene_text)}</pre></body></html>")
    path = os.path.join(out, "report.html")
    with open(path, "w") as f:
        f.write("\n".join(parts))
    return path


def load_run(d):
    """A run folder's summary, timeseries and events (and the ideal trial's, for --mode both)."""
    summary = json.load(open(os.path.join(d, "summary.json")))
    ideal, ideal_events = None, []
    if os.path.exists(os.path.join(d, "emulated", "timeseries.csv")):
        run, ideal_dir = os.path.join(d, "emulated"), os.path.join(d, "ideal")
        if os.path.exists(os.path.join(ideal_dir, "timeseries.csv")):
            ideal = read_csv(os.path.join(ideal_dir, "timeseries.csv"))
            ideal_events = read_events(os.path.join(ideal_dir, "events.jsonl"))
    elif os.path.exists(os.path.join(d, "timeseries.csv")):
        run = d
    else:
        raise NotAnOutput(f"{d}: summary.json but no timeseries.csv")
    scene_path = os.path.join(run, "scene.yaml")
    return {"dir": d, "summary": summary, "ts": read_csv(os.path.join(run, "timeseries.csv")),
            "events": read_events(os.path.join(run, "events.jsonl")), "ideal": ideal,
            "ideal_events": ideal_events,
            "scene_text": open(scene_path).read() if os.path.exists(scene_path) else "(no scene.yaml)",
            "title": f"{summary.get('scene', '?')} ({summary.get('mode', '?')})"}


def headline(summary, side=None):
    """The headline figures of one trial: of the run, or of one side of a --mode both run."""
    flat = flatten(summary)
    src = flatten(summary[side]) if side and isinstance(summary.get(side), dict) else flat
    if summary.get("mode") == "both" and side is None:
        src = flatten(summary.get("emulated", {}))
        src["status"], src["success"] = summary.get("status"), summary.get("success")
    return [src.get(k) for k in HEADLINE], [flat.get(k) for k in FIDELITY_HEADLINE]


def run_tables(summary):
    flat = flatten(summary)
    main = [(k, [v]) for k, v in flat.items()
            if not k.startswith(("emulated.", "ideal.")) and not isinstance(v, list)]
    tables = [("Summary", [], main)]
    if summary.get("mode") == "both":
        emu, _ = headline(summary, "emulated")
        ide, _ = headline(summary, "ideal")
        tables.insert(0, ("Headline figures, emulated and ideal", ["figure", "emulated", "ideal"],
                          [(k, [a, b]) for k, a, b in zip(HEADLINE, emu, ide)]))
    return tables


def compare(dirs, out, described):
    """Two or more runs: overlays (one colour per run, named by its scene) and their headline
    figures side by side (comparison.md and the report)."""
    runs = [load_run(d) for d in dirs]
    names = [r["title"] for r in runs]
    for i, r in enumerate(runs):  # the same scene twice: tell them apart by their folders
        if names.count(r["title"]) > 1:
            names[i] = f"{r['title']} [{os.path.basename(os.path.normpath(r['dir']))}]"
    panels = [("cage speed (mm/s)", lambda s: 1000 * norm3(s, "cage_v{}_m_s"), ("cage_vx_m_s",)),
              ("|F| on cage (N)", lambda s: norm3(s, "fc_{}_N"), ("fc_x_N",)),
              ("tool pos. error (mm)", lambda s: np.where(s["tool_err_m"] > 0, 1000 * s["tool_err_m"], np.nan),
               ("tool_err_m",)),
              ("pad force, sum (N)", lambda s: s["pad1_force_N"] + s["pad2_force_N"], ("pad1_force_N",)),
              ("cage vs virtual body (deg)",
               lambda s: quat_err_deg(quats(s, "cage_", len(s["t_s"])), quats(s, "cage_ref_", len(s["t_s"]))),
               ("cage_ref_qw",))]
    panels = [p for p in panels if any(has(r["ts"], *p[2]) for r in runs)]
    made = []
    # From the first release on (the take-off is not what runs are compared on), else all.
    released = [t for t in (release_time(r["events"]) for r in runs) if t is not None]
    start = min(released) - 0.5 if released else -math.inf
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(8, 2.0 * len(panels) + 1.2), squeeze=False)
    axes = axes[:, 0]
    for (ylabel, f, cols), ax in zip(panels, axes):
        for i, (r, name) in enumerate(zip(runs, names)):
            if has(r["ts"], *cols):
                m = r["ts"]["t_s"] >= start
                ax.plot(r["ts"]["t_s"][m], f(r["ts"])[m], f"C{i % 10}", lw=1, label=name)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{len(runs)} runs compared (the emulated trial of a --mode both run)"
                 + (f", from {start:.1f} s" if released else ""), fontsize=10)
    fig.tight_layout()
    save(fig, out, "comparison.png", made, described)

    rows = []
    lines = [zip(HEADLINE, *[headline(r["summary"])[0] for r in runs]),
             zip(FIDELITY_HEADLINE, *[headline(r["summary"])[1] for r in runs])]
    for block in lines:
        for key, *vals in block:
            if any(v is not None for v in vals):
                rows.append((key, vals))
    with open(os.path.join(out, "comparison.md"), "w") as f:
        f.write("| figure | " + " | ".join(names) + " |\n|---|" + "---|" * len(names) + "\n")
        for key, vals in rows:
            f.write(f"| `{key}` | " + " | ".join(fmt(v).replace("|", "\\|") for v in vals) + " |\n")
    folders = [("folder", [r["dir"] for r in runs])]
    text = "\n\n".join(f"# {n}\n{r['scene_text']}" for n, r in zip(names, runs))
    return made, [("Headline figures", ["figure"] + names, folders + rows)], text


def main(argv):
    ap = argparse.ArgumentParser(prog="zerog plot", description=__doc__.splitlines()[0])
    ap.add_argument("dir", nargs="+", help="a run folder (zerog run) or a batch folder (zerog batch); "
                    "two or more run folders are compared")
    ap.add_argument("--out", help="where the figures go (default: DIR/plots; for a comparison, "
                    "FIRST_DIR/plots/comparison)")
    ap.add_argument("--axes", help="batch heat map axes, 'KEY1,KEY2' (default: the first two)")
    ap.add_argument("--metric", action="append", default=[],
                    help="a batch figure to map and plot over the axes (a results.csv column; repeatable)")
    a = ap.parse_args(argv)
    d = a.dir[0]
    described = []
    try:
        if len(a.dir) > 1:
            for x in a.dir:
                if not os.path.exists(os.path.join(x, "summary.json")) or os.path.exists(os.path.join(x, "batch.json")):
                    raise NotAnOutput(f"{x} is not a zerog run folder: only runs can be compared")
            out = a.out or os.path.join(d, "plots", "comparison")
            os.makedirs(out, exist_ok=True)
            made, tables, text = compare(a.dir, out, described)
            title = "zerog comparison"
        elif os.path.exists(os.path.join(d, "batch.json")) and os.path.exists(os.path.join(d, "results.jsonl")):
            out = a.out or os.path.join(d, "plots")
            os.makedirs(out, exist_ok=True)
            made, table, text = batch_figures(d, out, a.axes, a.metric, described)
            tables = [("Summary", [], [(k, [v]) for k, v in table.items()])]
            title = f"zerog batch {table['sweep']}"
        elif os.path.exists(os.path.join(d, "summary.json")):
            r = load_run(d)
            out = a.out or os.path.join(d, "plots")
            os.makedirs(out, exist_ok=True)
            title = r["title"]
            made = run_figures(r["ts"], r["events"], out, title, r["ideal"], r["ideal_events"], described)
            tables, text = run_tables(r["summary"]), r["scene_text"]
        else:
            raise NotAnOutput(f"{d} is not a zerog run or batch folder: expected summary.json and "
                              "timeseries.csv (zerog run) or batch.json and results.jsonl (zerog batch)")
        if not made:
            raise NotAnOutput(f"{d}: nothing to plot (no columns zerog plot knows)")
        rep = report(out, title, made, tables, text)
        with open(os.path.join(out, "figures.json"), "w") as f:
            json.dump({"title": title, "figures": described}, f, indent=1)
    except NotAnOutput as e:
        print(f"zerog plot: error: {e}", file=sys.stderr)
        return 2
    except (ValueError, KeyError, IndexError, OSError) as e:
        # A file cut short or garbled (a run or batch killed mid-write, a disk that filled):
        # said in one line, not as a traceback.
        print(f"zerog plot: error: {' '.join(a.dir)}: a file cannot be read as zerog wrote it "
              f"(a run killed before its end?): {type(e).__name__}: {e}", file=sys.stderr)
        return 2
    print(f"zerog plot: {len(made)} figures and {os.path.basename(rep)} -> {out}")
    for p in made:
        print(f"  {os.path.basename(p)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
