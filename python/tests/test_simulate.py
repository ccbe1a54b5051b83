"""coop.simulate against `coop simulate` (the same closed loop: trajectory.csv's columns and
summary.json)."""
import json

import numpy as np

import coop

from conftest import run_coop


def read_csv(path):
    lines = [line for line in open(path) if not line.startswith("#")]
    names = lines[0].strip().split(",")
    values = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return {name: values[:, i] for i, name in enumerate(names)}


def test_reduced_plant_matches_coop_simulate(scenario_path, coop_executable, tmp_path):
    trajectory, summary = coop.simulate(scenario_path, plant="reduced", duration=0.5, noise=True,
                                        seed=7)
    done = run_coop(coop_executable, "simulate", scenario_path, "--plant", "reduced",
                    "--duration", "0.5", "--noise", "on", "--seed", "7", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    csv = read_csv(tmp_path / "trajectory.csv")
    assert summary["complete"] and summary["seed"] == 7 and summary["noise"]
    cli_summary = json.loads((tmp_path / "summary.json").read_text())
    for key in ("wall_time_s", "real_time_factor", "files", "figure_error"):
        summary.pop(key, None)
        cli_summary.pop(key, None)
    assert summary == cli_summary
    n = len(csv["t"])
    assert trajectory["t"].shape == (n,) and trajectory["tool_position"].shape == (n, 3)
    pairs = {"t": trajectory["t"], "tool_y": trajectory["tool_position"][:, 1],
             "tool_fx": trajectory["tool_wrench"][:, 0], "meas_fz": trajectory["measured_wrench"][:, 2],
             "ref_fx": trajectory["reference_wrench"][:, 0],
             "object_qw": trajectory["object_orientation"][:, 0],
             "object_z": trajectory["object_position"][:, 2],
             "internal_cmd": trajectory["internal_commanded"], "phase": trajectory["phase"]}
    for name, values in pairs.items():  # the CSV has 12 significant digits
        np.testing.assert_allclose(values, csv[name], rtol=1e-11, atol=1e-12, err_msg=name)


def test_reference_plant_runs(scenario_path):
    trajectory, summary = coop.simulate(scenario_path, plant="reference", duration=0.05,
                                        noise=False)
    assert summary["complete"] and summary["plant"] == "reference" and not summary["noise"]
    assert trajectory["t"][-1] == np.float64(0.05) or abs(trajectory["t"][-1] - 0.05) < 1e-12
    assert np.all(trajectory["constraint_error"] < 1e-6)
