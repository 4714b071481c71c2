"""`granmd reproduce PRESET --status` of a half-finished ensemble, and the progress.json it reads.

Four runs of a tiny preset: one finished, one killed (kill -9 after its first checkpoint), one
running (a live granmd in the directory), one never started. The table must say done, partial,
running and missing, with the time each reached; a "running" progress.json left by a dead process
or by another host that stopped writing must read as partial.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("GRANMD_BUILD_DIR", SOURCE / "build"))
GRANMD = os.environ.get("GRANMD_BINARY", str(BUILD / "granmd"))
OVERRIDES = ["system.n_particles=1500", "initial.relax_time=2", "run.duration=10",
             "output.trajectory_times=[5,10]", "analysis.distribution_times=[5,10]",
             "output.checkpoint_every=2.5", "output.progress=never"]


def preset_file(tmp_path):
    p = tmp_path / "half.toml"
    p.write_text(f"""name = "half"
primary = "s"
overrides = {json.dumps(OVERRIDES)}
[[sets]]
name = "s"
config = "{SOURCE / 'configs' / 'demo.toml'}"
seeds = [1, 2, 3, 4]
""")
    return p


def run_args(d, seed, *extra):
    cmd = [GRANMD, "run", str(SOURCE / "configs" / "demo.toml"), "--out", str(d), "--threads", "1"]
    for o in OVERRIDES + [f"initial.seed={seed}", *extra]:
        cmd += ["--set", o]
    return cmd


def status(preset, runs):
    r = subprocess.run([GRANMD, "reproduce", str(preset), "--runs-dir", str(runs), "--status"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    rows = {}
    for line in r.stdout.splitlines():
        words = line.split()
        if words and words[0].startswith("s/seed"):
            rows[words[0]] = line
    return r.stdout, rows


def test_progress_json_of_a_finished_and_a_stopped_run(tmp_path):
    d = tmp_path / "done"
    r = subprocess.run(run_args(d, 1), capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "dt = 0.0005" in (d / "config.toml").read_text()
    p = json.loads((d / "progress.json").read_text())
    assert p["state"] == "finished" and p["step"] == p["last_step"] and p["eta_seconds"] == 0
    assert p["t_end"] == pytest.approx(10.0) and p["particles"] == 1500 and p["particle_steps_per_second"] > 0
    assert p["pid"] > 0 and p["host"]
    # SIGTERM at step 8000 (t = 4, dt = 0.0005): a checkpoint, exit 143, progress.json "stopped" there
    s = tmp_path / "stopped"
    r = subprocess.run(run_args(s, 1), capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, GRANMD_FAULT_AT_STEP="8000:15"))
    assert r.returncode == 143, r.stderr
    p = json.loads((s / "progress.json").read_text())
    assert p["state"] == "stopped" and 8000 <= p["step"] < p["last_step"], p
    assert p["time"] == pytest.approx(p["step"] * 0.0005) and p["time"] < 5


def test_status_of_a_half_finished_ensemble(tmp_path):
    preset = preset_file(tmp_path)
    runs = tmp_path / "runs"
    base = runs / "half" / "s"
    # seed 1: finished
    r = subprocess.run(run_args(base / "seed1", 1), capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    # seed 2: killed at step 12000 (t = 6), after the checkpoint at t = 5
    r = subprocess.run(run_args(base / "seed2", 2), capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, GRANMD_FAULT_AT_STEP="12000:9"))
    assert r.returncode == -signal.SIGKILL, r.stderr
    # seed 3: running (a longer run of the same configuration: run.duration may change on a restart)
    live = subprocess.Popen(run_args(base / "seed3", 3, "run.duration=100000"), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        end = time.time() + 120
        while time.time() < end and not (base / "seed3" / "progress.json").is_file():
            time.sleep(0.1)
        text, rows = status(preset, runs)
    finally:
        live.kill()
        live.wait()
    assert set(rows) == {"s/seed1", "s/seed2", "s/seed3", "s/seed4"}, text
    assert rows["s/seed1"].split()[1:5] == ["done", "10", "of", "10"], text
    assert rows["s/seed2"].split()[1] == "partial", text
    assert rows["s/seed2"].split()[2] == "6", text  # t reached: its last progress report, t = 6
    assert "is gone" in rows["s/seed2"], text
    assert rows["s/seed3"].split()[1] == "running", text
    assert f"pid {live.pid}" in rows["s/seed3"], text
    assert rows["s/seed4"].split()[1] == "missing", text
    assert "4 run(s): 1 done, 1 running, 1 partial, 1 missing" in text, text
    assert "particle-steps left" in text, text

    # the killed process's progress.json, as if from another host that stopped writing 10 min ago
    pj = base / "seed3" / "progress.json"
    p = json.loads(pj.read_text())
    p.update(host="elsewhere", updated_unix=time.time() - 600)
    pj.write_text(json.dumps(p))
    text, rows = status(preset, runs)
    assert rows["s/seed3"].split()[1] == "partial" and "no progress for 10 min" in rows["s/seed3"], text
    # and the same file freshly written by that host: running (its pid cannot be checked from here)
    p.update(updated_unix=time.time())
    pj.write_text(json.dumps(p))
    text, rows = status(preset, runs)
    assert rows["s/seed3"].split()[1] == "running" and "on elsewhere" in rows["s/seed3"], text


def test_plan_json_and_only(tmp_path):
    """--plan json lists every run with its state and command and runs nothing; --only runs just
    the runs named and stops before the ensembles while others are unfinished."""
    preset = preset_file(tmp_path)
    runs = tmp_path / "runs"
    base = ["--runs-dir", str(runs), "--threads", "1", "--no-figures", "--progress-every", "0"]
    r = subprocess.run([GRANMD, "reproduce", str(preset), *base, "--plan", "json"], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    plan = json.loads(r.stdout)
    assert [x["label"] for x in plan["runs"]] == [f"s/seed{k}" for k in (1, 2, 3, 4)]
    assert all(x["state"] == "missing" and x["command"][1] == "run" for x in plan["runs"])
    assert "initial.seed=3" in plan["runs"][2]["overrides"] and plan["collect"][-1] == "--collect"
    assert not runs.exists(), "--plan ran something"
    bad = subprocess.run([GRANMD, "reproduce", str(preset), *base, "--only", "s/seed9"], capture_output=True,
                         text=True, timeout=120)
    assert bad.returncode == 2 and "set s has no seed 9" in bad.stderr, bad.stderr
    r = subprocess.run([GRANMD, "reproduce", str(preset), *base, "--only", "s/seed2"], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "3 other run(s) of the preset are not finished" in r.stdout, r.stdout
    assert (runs / "half" / "s" / "seed2" / "timing.json").is_file()
    assert not (runs / "half" / "s" / "seed1").exists() and not (runs / "half" / "s" / "ensemble").exists()
    plan = json.loads(subprocess.run([GRANMD, "reproduce", str(preset), *base, "--plan", "json", "--only", "s/seed2"],
                                     capture_output=True, text=True, timeout=120).stdout)
    assert [(x["label"], x["state"], x["command"]) for x in plan["runs"]] == [("s/seed2", "finished", None)]
    c = subprocess.run([GRANMD, "reproduce", str(preset), *base, "--collect"], capture_output=True, text=True,
                       timeout=120)
    assert c.returncode == 2 and "3 run(s) of 4 are not finished" in c.stderr, c.stderr


def test_the_wait_policy_is_passive_unless_the_user_sets_one(tmp_path):
    """granmd sets OMP_WAIT_POLICY=passive when it is unset (libgomp reads it at load: granmd runs
    itself again), keeps a user's value, and timing.json says which was in force."""
    for env_value, expected in ((None, "passive"), ("active", "active"), ("PASSIVE", "PASSIVE")):
        env = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"}
        if env_value is not None:
            env["OMP_WAIT_POLICY"] = env_value
        d = tmp_path / f"run-{expected}"
        r = subprocess.run(run_args(d, 1, "run.duration=1"), capture_output=True, text=True, timeout=300, env=env)
        assert r.returncode == 0, r.stderr
        assert json.loads((d / "timing.json").read_text())["omp_wait_policy"] == expected
