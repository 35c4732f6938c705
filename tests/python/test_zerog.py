"""The Python module against the command line, and its own promises (docs/python.md).

Run by ctest (python.pytest) with PYTHONPATH at the build tree's module, ZEROG_BIN the zerog
program and ZEROG_SOURCE_DIR the repository. Trials are cut short (duration_s) so that the file
runs in a few seconds.
"""

import json
import os
import subprocess

import numpy as np
import pytest

import zerog

SOURCE = os.environ.get("ZEROG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
ZEROG_BIN = os.environ.get("ZEROG_BIN", os.path.join(SOURCE, "build", "zerog"))


def scene_path(name):
    return os.path.join(SOURCE, "scenes", name)


def without_wall_time(summary):
    """A summary with its wall-clock times removed (the one figure that differs run to run)."""
    if isinstance(summary, dict):
        return {k: without_wall_time(v) for k, v in summary.items() if k != "wall_time_s"}
    if isinstance(summary, list):
        return [without_wall_time(v) for v in summary]
    return summary


# A strike of the probe on the emulated target, cut 1 s after the first contact (10.4 s): the
# contact and the fidelity figures of mode both.
PROBE_SETS = ["duration_s=11.5"]


@pytest.mark.parametrize("mode", ["emulated", "both"])
def test_run_gives_the_command_lines_summary(tmp_path, mode):
    out = tmp_path / "cli"
    cmd = [ZEROG_BIN, "run", scene_path("probe_impact.yaml"), "--out", str(out), "--mode", mode]
    for s in PROBE_SETS:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out / "summary.json") as f:
        cli = json.load(f)
    scene = zerog.load_scene(scene_path("probe_impact.yaml"), set=PROBE_SETS)
    module = zerog.run(scene, out=str(tmp_path / "module"), mode=mode)
    assert without_wall_time(module) == without_wall_time(cli)
    if mode == "both":
        assert module["fidelity"]["pre_contact_pos_err_rms_m"] is not None
    # And the files of the two runs are the same bytes.
    sub = "emulated/" if mode == "both" else ""
    for name in ("timeseries.csv", "events.jsonl"):
        assert (out / (sub + name)).read_bytes() == (tmp_path / "module" / (sub + name)).read_bytes()


def test_stepping_gives_the_same_summary_as_run():
    scene = zerog.load_scene(scene_path("probe_impact.yaml"), set=PROBE_SETS)
    trial = zerog.Trial(scene)
    n = 1  # the last step() returns False
    while trial.step():
        n += 1
    stepped = trial.run()
    assert trial.finished and trial.steps == n
    assert without_wall_time(stepped) == without_wall_time(zerog.run(scene))


def test_state_holds_floats_and_arrays():
    scene = zerog.load_scene(scene_path("capture_static.yaml"), set=["duration_s=0.05"])
    trial = zerog.Trial(scene)
    for _ in range(10):
        trial.step()
    s = trial.state()
    assert s["t_s"] == pytest.approx(0.01)
    assert s["vehicle_p_W_m"].shape == (3,) and s["cage_R_WC"].shape == (3, 3)
    assert s["tool_X_WT"].shape == (4, 4) and s["arm_q_rad"].shape == (7,)
    assert s["rotor_omega_rad_s"].shape == (4,)
    assert s["capture_phase"] == "idle"
    assert isinstance(s["servo_alpha_rad"], float)
    ideal = zerog.Trial(scene, mode="ideal")
    ideal.step()
    assert ideal.state()["cage_p_W_m"].shape == (3,)


def test_errors_are_exceptions_with_the_command_lines_message():
    with pytest.raises(zerog.SceneError, match=r"unknown_key\.yaml:6: drone\.airframe\.mas_kg: "
                                               r"unknown key"):
        zerog.load_scene(os.path.join(SOURCE, "tests", "data", "unknown_key.yaml"))
    with pytest.raises(zerog.SceneError, match=r"drone\.airframe\.mass_kg: '-1' must be > 0"):
        zerog.load_scene(scene_path("hover.yaml"), set=["drone.airframe.mass_kg=-1"])
    with pytest.raises(zerog.SceneError, match=r"arm\.planner"):
        zerog.load_scene(scene_path("capture_static.yaml"), set=["arm.planner=nonesuch"])
    with pytest.raises(ValueError):
        zerog.run(zerog.load_scene(scene_path("hover.yaml")), mode="sideways")
    # A planner that raises stops the trial with its exception.
    class Broken:
        def tick(self, obs):
            raise RuntimeError("broken law")

    scene = zerog.load_scene(scene_path("capture_static.yaml"), set=["arm.start_s=0.01"])
    with pytest.raises(RuntimeError, match="broken law"):
        zerog.Trial(scene, planner=Broken()).run()


def test_to_yaml_loads_back_to_the_same_scene():
    scene = zerog.load_scene(scene_path("capture_static.yaml"), set=["arm.planner=straight_line"])
    text = scene.to_yaml()
    assert "planner: straight_line" in text
    assert zerog.scene_from_yaml(text, "echo.yaml").to_yaml() == text


# capture_static cut short after the capture: the arm starts at 6.5 s and the example law holds
# the target from 14.4 s.
CAPTURE_SETS = ["duration_s=15"]


@pytest.mark.parametrize("mode", ["emulated", "ideal"])
def test_a_python_planner_captures_the_static_target(mode):
    scene = zerog.load_scene(scene_path("capture_static.yaml"), set=CAPTURE_SETS)
    law = zerog.examples.ApproachPlanner()
    summary = zerog.Trial(scene, mode=mode, planner=law).run()
    assert summary["capture"]["captured"] is True, summary["capture"]
    assert summary["capture"]["phase"] == "hold"
    # tick was called at arm.control_rate_hz (250 Hz) from arm.start_s (6.5 s) on.
    assert law.ticks == pytest.approx(250 * (15 - 6.5), abs=2)


def test_read_run_gives_arrays_events_and_summary(tmp_path):
    scene = zerog.load_scene(scene_path("probe_impact.yaml"), set=PROBE_SETS)
    summary = zerog.run(scene, out=str(tmp_path / "one"))
    r = zerog.read_run(str(tmp_path / "one"))
    assert r["summary"] == summary
    ts = r["timeseries"]
    assert len(ts["t_s"]) == 1151 and np.all(np.diff(np.asarray(ts["t_s"])) > 0)
    assert r["events"][-1]["type"] == "end"
    zerog.run(scene, out=str(tmp_path / "both"), mode="both")
    b = zerog.read_run(str(tmp_path / "both"))
    assert b["summary"]["mode"] == "both" and "t_s" in b["ideal"]["timeseries"]


def test_batch_on_threads_gives_each_runs_summary():
    scenes = []
    for seed in (1, 2, 3):
        s = zerog.load_scene(scene_path("probe_impact.yaml"), set=["duration_s=6.5"])
        s.seed = seed
        scenes.append(s)
    summaries = zerog.batch(scenes, jobs=2)
    assert [x["seed"] for x in summaries] == [1, 2, 3]
    for s, x in zip(scenes, summaries):
        assert without_wall_time(x) == without_wall_time(zerog.run(s))


def test_batch_of_a_sweep_file_runs_its_trials_in_its_mode():
    path = os.path.join(SOURCE, "tests", "data", "sweep_small.yaml")
    trials, mode = zerog.load_sweep(path)
    summaries = zerog.batch(path, jobs=2)
    assert len(summaries) == len(trials) > 1
    for (params, scene), x in zip(trials, summaries):
        assert x["mode"] == mode and x["seed"] == scene.seed and params
    for k in (0, len(trials) - 1):  # the first and the last trial, run alone
        assert without_wall_time(summaries[k]) == without_wall_time(zerog.run(trials[k][1], mode=mode))


def rss_kB():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def test_no_leak_across_many_trials():
    # 1000 short trials with the arm (the largest trial: Bullet world, FCL bodies, KDL chain, a
    # Python law), each with an ideal run beside it. A live trial of this scene holds about 7 MB
    # (measured: RSS with one more trial alive), so leaking even 1 % of one per trial would grow
    # RSS by 70 MB over 1000; measured, RSS grew by 20 kB after a warm-up of 20 trials. The bound
    # of 8 MB separates the two with room for the allocator's own growth. About 1 s.
    scene = zerog.load_scene(scene_path("capture_static.yaml"),
                             set=["duration_s=0.02", "arm.start_s=0.0", "arm.observe_s=0.0"])

    def one():
        t = zerog.Trial(scene, planner=zerog.examples.ApproachPlanner(observe_s=0.0))
        t.run()
        t.state()
        zerog.run(scene, mode="ideal")

    for _ in range(20):
        one()
    before = rss_kB()
    for _ in range(1000):
        one()
    grown_kB = rss_kB() - before
    assert grown_kB < 8 * 1024, f"RSS grew by {grown_kB} kB over 1000 trials"


def test_a_python_controller_hovers():
    # hover's take-off to 1 m in 2 s, then its hold: the Python law (the paper's cascade, P and
    # D only) flies it from the measurements. Cut at 5.5 s, before the script's first step.
    scene = zerog.load_scene(scene_path("hover.yaml"), set=["duration_s=5.5"])
    law = zerog.examples.HoverController()
    trial = zerog.Trial(scene, controller=law)
    summary = trial.run()
    assert summary["status"] == "ok", summary["status"]
    p = trial.state()["vehicle_p_W_m"]
    # Within 3 cm of the set point: without an integrator the P-D altitude loop sags by the
    # rotors' noise (a few mm, robot/controller.hpp), far inside that.
    assert np.linalg.norm(p - np.array([0.0, 0.0, 1.0])) < 0.03, p
    # Called at control.rates.rate_hz (1 kHz) every step of the trial.
    assert law.ticks == 5500
    with pytest.raises(ValueError):
        zerog.Trial(scene, mode="ideal", controller=law)
