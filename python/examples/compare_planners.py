#!/usr/bin/env python3
"""The worked example of docs/python.md: a capture law written in Python against the shipped
C++ one on capture_drift, each in the emulated and the ideal trial, plotted.

    PYTHONPATH=build/python python3 python/examples/compare_planners.py --out runs/planners

Writes each run's files under --out (read back with zerog.read_run) and planners.png there.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import zerog  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--scene", default=os.path.join(ROOT, "scenes", "capture_drift.yaml"))
    p.add_argument("--out", default="runs/planners")
    p.add_argument("--from-s", type=float, default=6.0, help="plot from (the release: 6 s)")
    a = p.parse_args()
    scene = zerog.load_scene(a.scene)

    runs = {}
    for law in ("shipped", "python"):
        for mode in ("emulated", "ideal"):
            out = os.path.join(a.out, f"{law}_{mode}")
            planner = zerog.examples.ApproachPlanner() if law == "python" else None
            s = zerog.Trial(scene, mode=mode, planner=planner, out=out).run()
            c = s["capture"]
            print(f"{law:8s} {mode:9s} captured={c['captured']} at {c['captured_at_s']} s, "
                  f"phase {c['phase']}, peak force {s['contact']['peak_force_N']} N, "
                  f"final speed {c['final_speed_m_s']} m/s")
            runs[law, mode] = zerog.read_run(out)["timeseries"]

    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for (law, mode), ts in runs.items():
        t = np.asarray(ts["t_s"])
        style = "-" if mode == "emulated" else "--"
        colour = "C0" if law == "shipped" else "C1"
        label = f"{law} law, {mode}"
        ax[0].plot(t, np.asarray(ts["tool_err_m"]) * 1e3, style, color=colour, label=label)
        ax[1].plot(t, np.asarray(ts["capture_phase"]), style, color=colour, label=label)
        speed = np.hypot(np.hypot(ts["cage_vx_m_s"], ts["cage_vy_m_s"]), ts["cage_vz_m_s"])
        ax[2].plot(t, np.asarray(speed) * 1e3, style, color=colour, label=label)
    ax[0].set_ylabel("tool error (mm)")
    ax[0].set_yscale("log")
    ax[0].set_ylim(0.05, 500)
    ax[1].set_ylabel("capture phase")
    ax[1].set_yticks(range(len(zerog.PHASES)), zerog.PHASES)
    ax[2].set_ylabel("cage speed (mm/s)")
    ax[2].set_ylim(0, 80)
    ax[2].set_xlim(a.from_s, None)
    ax[2].set_xlabel("t (s)")
    ax[0].legend(fontsize=8)
    ax[0].set_title(f"{scene.name}: a Python capture law against the shipped one")
    fig.tight_layout()
    path = os.path.join(a.out, "planners.png")
    fig.savefig(path, dpi=90)
    print("figure:", path)


if __name__ == "__main__":
    main()
