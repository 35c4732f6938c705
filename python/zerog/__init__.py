"""zerog from Python: scenes, trials, runs and their files (docs/python.md).

    import zerog
    scene = zerog.load_scene("scenes/capture_static.yaml", set=["duration_s=12"])
    summary = zerog.run(scene, mode="both")          # summary.json's figures, as a dict
    trial = zerog.Trial(scene, planner=MyPlanner())  # tick(obs) -> {"V_WT": ..., ...}
    while trial.step():
        state = trial.state()                        # floats and numpy arrays
    run = zerog.read_run("runs/capture_static")      # timeseries, events, summary

The simulation is the C++ one (zerog._core): the same scene loader, trial loop and run files as
the `zerog` command.
"""

import csv
import json
import os

import numpy as np

from ._core import (  # noqa: F401  (the package's face)
    PHASES,
    Scene,
    SceneError,
    Trial,
    load_scene,
    load_sweep,
    rotation_error,
    run,
    scene_from_yaml,
)
from . import _core, examples  # noqa: F401,E402

__all__ = [
    "PHASES",
    "Scene",
    "SceneError",
    "Trial",
    "batch",
    "load_scene",
    "load_sweep",
    "read_run",
    "rotation_error",
    "run",
    "scene_from_yaml",
]


def batch(scenes_or_sweep, jobs=1, mode=None):
    """Runs trials on `jobs` worker threads, the GIL released while they step; their summaries,
    in order. scenes_or_sweep: a list of scenes (run in `mode`, default emulated), or a sweep
    file's path (its trials, in its mode unless `mode` is given)."""
    if isinstance(scenes_or_sweep, (str, os.PathLike)):
        trials, sweep_mode = load_sweep(os.fspath(scenes_or_sweep))
        return _core.batch([s for _, s in trials], jobs, mode or sweep_mode)
    return _core.batch(list(scenes_or_sweep), jobs, mode or "emulated")


def _read_timeseries(path):
    """timeseries.csv as {column: float array} (a pandas DataFrame when pandas is present)."""
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    columns = {name: data[:, k] for k, name in enumerate(header)}
    try:
        import pandas

        return pandas.DataFrame(columns)
    except ImportError:
        return columns


def _read_events(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def read_run(directory):
    """A run's files: {"summary", "events", "timeseries"} for one trial; for a run of mode
    both, {"summary", "events", "emulated": {...}, "ideal": {...}}."""
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    out = {"summary": summary, "events": _read_events(os.path.join(directory, "events.jsonl"))}
    if summary.get("mode") == "both":
        for sub in ("emulated", "ideal"):
            out[sub] = read_run(os.path.join(directory, sub))
    else:
        out["timeseries"] = _read_timeseries(os.path.join(directory, "timeseries.csv"))
    return out
