#!/usr/bin/env python3
"""What driving a trial from Python costs (docs/python.md, "Cost"):

  1. the same trial three ways: `zerog run` (the program, its summary's wall_time_s, which
     counts the trial and its files, not the process start), zerog.run (the module, one call)
     and zerog.Trial stepped from Python (`while t.step(): pass`), with the run's files written
     as the program writes them, and again without files;
  2. a capture law written in Python against the shipped C++ one: the trial's time with each,
     and the time inside the Python tick itself, per tick.

    PYTHONPATH=build/python python3 bench/python_bench.py [--zerog build/zerog] [--repeats 3]

Each figure is the best of --repeats (the least disturbed by other work on the machine).
"""

import argparse
import json
import os
import subprocess
import tempfile
import time

import zerog

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def best(f, repeats):
    return min(f() for _ in range(repeats))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--zerog", default=os.path.join(ROOT, "build", "zerog"))
    p.add_argument("--scene", default=os.path.join(ROOT, "scenes", "capture_static.yaml"))
    p.add_argument("--duration", type=float, default=12.0)
    p.add_argument("--repeats", type=int, default=3)
    a = p.parse_args()
    sets = [f"duration_s={a.duration}"]
    scene = zerog.load_scene(a.scene, set=sets)

    def cli():
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([a.zerog, "run", a.scene, "--out", d, "--set", sets[0]], check=True,
                           stdout=subprocess.DEVNULL)
            with open(os.path.join(d, "summary.json")) as f:
                return json.load(f)["wall_time_s"]

    def module_run(with_files):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            zerog.run(scene, out=d if with_files else None)
            return time.perf_counter() - t0

    def stepped(with_files):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            t = zerog.Trial(scene, out=d if with_files else None)
            while t.step():
                pass
            t.run()
            return time.perf_counter() - t0

    t_cli = best(cli, a.repeats)
    t_run_f, t_step_f = (best(lambda: f(True), a.repeats) for f in (module_run, stepped))
    t_run, t_step = (best(lambda: f(False), a.repeats) for f in (module_run, stepped))
    steps = zerog.Trial(scene).run()["steps"]
    print(f"trial: {scene.name}, {a.duration} s simulated, {steps} steps (best of {a.repeats})")
    print("  with the run's files written:")
    print(f"    zerog run (program, summary wall_time_s)  {t_cli:7.3f} s")
    print(f"    zerog.run(out=...)                        {t_run_f:7.3f} s   {t_run_f / t_cli:5.2f}x")
    print(f"    zerog.Trial(out=...), step() from Python  {t_step_f:7.3f} s   "
          f"{t_step_f / t_cli:5.2f}x")
    print("  no files:")
    print(f"    zerog.run                                 {t_run:7.3f} s")
    print(f"    zerog.Trial, step() from Python           {t_step:7.3f} s   {t_step / t_run:5.2f}x")
    print(f"  per step from Python: {(t_step - t_run) / steps * 1e6:+.2f} us on "
          f"{t_run / steps * 1e6:.2f} us")

    if not scene.has_arm:
        return

    class Timed(zerog.examples.ApproachPlanner):
        def __init__(self):
            super().__init__()
            self.inside_s = 0.0

        def tick(self, obs):
            t0 = time.perf_counter()
            r = super().tick(obs)
            self.inside_s += time.perf_counter() - t0
            return r

    def with_python_law():
        law = Timed()
        t0 = time.perf_counter()
        zerog.Trial(scene, planner=law).run()
        return time.perf_counter() - t0, law

    def with_shipped_law():
        t0 = time.perf_counter()
        zerog.Trial(scene).run()
        return time.perf_counter() - t0

    runs = [with_python_law() for _ in range(a.repeats)]
    t_py, law = min(runs, key=lambda r: r[0])
    t_cpp = best(with_shipped_law, a.repeats)
    print(f"capture law: {law.ticks} ticks at arm.control_rate_hz")
    print(f"  shipped C++ law, trial                    {t_cpp:7.3f} s")
    print(f"  Python law (zerog.examples), trial        {t_py:7.3f} s   "
          f"{(t_py - t_cpp) / law.ticks * 1e6:+.1f} us per tick")
    print(f"  inside the Python tick                    {law.inside_s / law.ticks * 1e6:7.1f} us "
          f"per tick; the rest of the difference is the call, obs and command")


if __name__ == "__main__":
    main()
