"""`granmd reproduce --scheduler slurm` on a real Slurm: a one-node cluster (Debian's slurm-wlm and
munge) started on this machine by scripts/slurm_one_node.sh and stopped at the end.

The preset is an array of 4 runs (2 sets x 2 seeds). One running task gets SIGTERM through
`scancel --signal=TERM` (what Slurm's --signal does before a wall-time limit): granmd writes a
checkpoint and exits 143, the task requeues itself and continues from the checkpoint. The dependent
job then reduces each set and writes the report. Every run's thermo.csv and every table of both
ensembles must equal, byte for byte, those of a local `granmd reproduce` of the same preset.

If the cluster cannot start (not root, slurmd refused), the test fails and says why: CI runs as
root, and there the cluster must start.
"""
from __future__ import annotations

import json
import os
import subprocess
import time
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("GRANMD_BUILD_DIR", SOURCE / "build"))
GRANMD = os.environ.get("GRANMD_BINARY", str(BUILD / "granmd"))
STARTER = SOURCE / "scripts" / "slurm_one_node.sh"

PRESET = """name = "tiny"
primary = "s"
overrides = ["system.n_particles=3000", "initial.relax_time=2", "run.duration=60",
             "output.trajectory_times=[30,60]", "analysis.distribution_times=[30,60]",
             "output.checkpoint_every=5", "output.progress=never"]
[plot]
times = [30, 60]
[[sets]]
name = "s"
config = "{config}"
seeds = [1, 2]
[[sets]]
name = "t"
config = "{config}"
seeds = [1, 2]
overrides = ["friction.mu=0.1"]
"""


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    d = tmp_path_factory.mktemp("slurm")
    if os.geteuid() != 0:
        pytest.fail("the one-node Slurm needs root (slurmd starts jobs as their user); CI runs as root")
    r = subprocess.run(["bash", str(STARTER), "start", str(d)], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        pytest.fail(f"the one-node Slurm did not start: {r.stderr.strip() or r.stdout.strip()}")
    env = dict(os.environ, SLURM_CONF=str(d / "slurm.conf"))
    yield env
    subprocess.run(["bash", str(STARTER), "stop", str(d)], capture_output=True, timeout=60)


def sh(cmd, env, **kw):
    return subprocess.run(cmd, env=env, capture_output=True, text=True, **kw)


def reproduce(preset, runs, env, *extra):
    return sh([GRANMD, "reproduce", str(preset), "--runs-dir", str(runs), "--no-figures",
               "--progress-every", "0", *extra], env, timeout=900)


def wait_for(what, predicate, timeout, poll=0.5):
    end = time.time() + timeout
    while time.time() < end:
        if predicate():
            return
        time.sleep(poll)
    pytest.fail(f"timed out after {timeout} s waiting for {what}")


def job_state(job, env):
    out = sh(["scontrol", "show", "job", str(job)], env).stdout
    for word in out.split():
        if word.startswith("JobState="):
            return word.split("=", 1)[1]
    return None


def comparable(path, runs_dir):
    """A file's bytes with the runs directory's own path taken out (summary.json and runs.csv
    name the run directories)."""
    return path.read_bytes().replace(str(runs_dir).encode(), b"RUNS")


def test_array_with_a_sigterm_and_requeue_equals_a_local_reproduce(cluster, tmp_path):
    env = cluster
    preset = tmp_path / "tiny.toml"
    preset.write_text(PRESET.format(config=SOURCE / "configs" / "demo.toml"))
    runs = tmp_path / "slurm-runs"

    # the plan and the dry run submit nothing
    dry = reproduce(preset, runs, env, "--scheduler", "slurm", "--dry-run", "--time", "10:00")
    assert dry.returncode == 0, dry.stdout + dry.stderr
    script = (runs / "tiny" / "slurm" / "runs.sbatch").read_text()
    for line in ("#SBATCH --array=0-3", "#SBATCH --requeue", "#SBATCH --signal=TERM@300",
                 "#SBATCH --time=10:00", "scontrol requeue"):
        assert line in script, script
    assert sh(["squeue", "-h"], env).stdout.strip() == ""

    sub = reproduce(preset, runs, env, "--scheduler", "slurm", "--time", "10:00", "--cpus-per-run", "1")
    assert sub.returncode == 0, sub.stdout + sub.stderr
    array, collect = sub.stdout.strip().splitlines()[-1].split()
    jobs = json.loads((runs / "tiny" / "slurm" / "jobs.json").read_text())
    assert jobs["array_job"] == array and jobs["collect_job"] == collect
    assert jobs["tasks"] == ["s/seed1", "s/seed2", "t/seed1", "t/seed2"]

    # task 0 (s/seed1): once it runs past its first checkpoint, SIGTERM it as Slurm would
    d0 = runs / "tiny" / "s" / "seed1"

    def stepping():
        try:
            p = json.loads((d0 / "progress.json").read_text())
        except (OSError, ValueError):
            return False
        return p.get("state") == "running" and (d0 / "checkpoint.h5").is_file()

    wait_for("s/seed1 to pass its first checkpoint", stepping, 180, poll=0.1)
    assert not (d0 / "timing.json").exists(), "the run finished before it could be signalled: make it longer"
    # (scancel may exit non-zero, e.g. 229 = ESLURM_ALREADY_DONE % 256, although the step got the
    # signal: Slurm 22.05 reports on the array's other records too. The effect is checked below.)
    scancel = sh(["scancel", "--signal=TERM", f"{array}_0"], env)

    wait_for("the collect job to end", lambda: job_state(collect, env) in ("COMPLETED", "FAILED", "CANCELLED",
                                                                         "TIMEOUT", "OUT_OF_MEMORY"), 600, poll=1)
    log0 = (runs / "tiny" / "slurm" / "logs" / f"run-{array}_0.out").read_text()
    assert "SIGTERM received: stopped at step" in log0, f"scancel rc {scancel.returncode}: {scancel.stderr}\n{log0}"
    assert "requeueing" in log0 and "restart 1" in log0, log0
    assert "[restart] s/seed1" in log0, log0
    collect_log = (runs / "tiny" / "slurm" / "logs" / f"collect-{collect}.out").read_text()
    assert job_state(collect, env) == "COMPLETED", collect_log
    assert (runs / "tiny" / "report" / "report.md").is_file(), collect_log

    status = reproduce(preset, runs, env, "--status")
    assert status.returncode == 0 and "4 run(s): 4 done" in status.stdout, status.stdout + status.stderr

    # the same preset run here, without Slurm and without a signal
    local = tmp_path / "local-runs"
    ref = reproduce(preset, local, env, "--jobs", "2", "--threads", "1")
    assert ref.returncode == 0, ref.stdout + ref.stderr
    compared = 0
    for s in ("s", "t"):
        for seed in (1, 2):
            a = runs / "tiny" / s / f"seed{seed}" / "thermo.csv"
            b = local / "tiny" / s / f"seed{seed}" / "thermo.csv"
            assert a.read_bytes() == b.read_bytes(), f"{s}/seed{seed}: thermo.csv differs"
        ea, eb = runs / "tiny" / s / "ensemble", local / "tiny" / s / "ensemble"
        files = sorted(p.relative_to(eb) for p in eb.rglob("*") if p.suffix in (".csv", ".json"))
        assert len(files) > 10, files
        for f in files:
            assert comparable(ea / f, runs) == comparable(eb / f, local), f"{s}/ensemble/{f} differs"
            compared += 1
    assert compared > 20


def readme_cluster_blocks():
    text = (SOURCE / "README.md").read_text()
    section = text[text.index("\n## On a cluster (Slurm)\n"):]
    section = section[:section.index("\n## ", 5)]
    blocks = section.split("```sh\n")[1:]
    return [b[:b.index("\n```")] for b in blocks]


def test_readme_cluster_lines_run_as_written(cluster, tmp_path):
    """README's login-node lines, with the one line of the user's settings set to this cluster's."""
    env = dict(cluster, PATH=f"{Path(GRANMD).parent}:{cluster['PATH']}")
    blocks = readme_cluster_blocks()
    assert len(blocks) == 2, blocks
    lines = blocks[1].splitlines()
    settings = [i for i, line in enumerate(lines) if line.rstrip().endswith("# your settings")]
    assert len(settings) == 1, lines
    preset = tmp_path / "tiny.toml"
    preset.write_text(PRESET.format(config=SOURCE / "configs" / "demo.toml"))
    runs = tmp_path / "runs"
    lines[settings[0]] = f"PRESET={preset} RUNS={runs} PARTITION=debug WALL=10:00 CPUS=1"
    script = tmp_path / "lines.sh"
    script.write_text("set -e\n" + "\n".join(lines) + "\n")
    r = sh(["bash", str(script)], env, cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "submitted the runs as job array" in r.stdout and "s/seed1" in r.stdout, r.stdout
    jobs = json.loads((runs / "tiny" / "slurm" / "jobs.json").read_text())
    collect = jobs["collect_job"]
    wait_for("the collect job to end", lambda: job_state(collect, env) in ("COMPLETED", "FAILED", "CANCELLED"),
             600, poll=1)
    assert job_state(collect, env) == "COMPLETED"
    assert (runs / "tiny" / "report" / "report.md").is_file()
