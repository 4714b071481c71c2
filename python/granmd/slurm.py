"""granmd reproduce on a Slurm cluster: the batch scripts, their submission and the job ids.

`granmd reproduce PRESET --scheduler slurm` writes into RUNS_DIR/<preset>/slurm/

- runs.sbatch: one job array, one task per run that is not finished. Each task runs
  `granmd reproduce PRESET --task SET/SEED`, which looks at the run directory and becomes
  (exec) `granmd run` -- fresh, or `--restart` where a checkpoint exists -- or does nothing where
  the run is finished: a task can be run any number of times. The run's threads are the task's
  CPUs (SLURM_CPUS_PER_TASK). `--signal=TERM@S` makes Slurm send SIGTERM S seconds before the
  wall-time limit; granmd writes a checkpoint and exits 143, and the script then requeues its
  own task (`scontrol requeue JOB_TASK`), which continues bit for bit where it stopped. The run
  is started through srun so that it is a job step: Slurm's --signal and `scancel --signal`
  reach job steps, not the batch shell.
- collect.sbatch: submitted with --dependency=afterany on the array; runs the ensemble
  reductions, the figures and the report (`granmd reproduce PRESET --collect`), and fails,
  naming them, if some runs did not finish.
- jobs.json: the job ids, the array's task -> run table and the commands, for --status and for
  other tools.
The scripts name every path absolutely (the runs directory, the binary, the preset), so they can
be read, edited and resubmitted by hand (`sbatch runs.sbatch`). The run list is written into
runs.sbatch itself: Slurm copies a script when it is submitted, so rewriting it for a later
submission never changes what a queued task of an earlier one runs.
"""
from __future__ import annotations

import json
import re
import shlex
import shutil
import subprocess
import time

REQUEUE_EXIT = 143  # 128 + SIGTERM: granmd stopped politely with a checkpoint


class SlurmError(RuntimeError):
    pass


def check_walltime(text):
    """Slurm's --time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S."""
    if text is None:
        return None
    if not re.fullmatch(r"(\d+-)?\d+(:\d{1,2}){0,2}", text):
        raise SlurmError(f"--time {text!r}: not a Slurm wall time (e.g. 12:00:00, 2-00:00:00, 90)")
    return text


def walltime_seconds(text):
    """Seconds of a Slurm wall time (M, M:S, H:M:S, D-H, D-H:M, D-H:M:S)."""
    days = 0
    if "-" in text:
        d, text = text.split("-", 1)
        days = int(d)
        parts = [int(x) for x in text.split(":")]
        h, m, s = (parts + [0, 0])[:3]
    else:
        parts = [int(x) for x in text.split(":")]
        if len(parts) == 1:
            h, m, s = 0, parts[0], 0
        elif len(parts) == 2:
            h, m, s = 0, parts[0], parts[1]
        else:
            h, m, s = parts
    return ((days * 24 + h) * 60 + m) * 60 + s


def sbatch_header(lines):
    return "".join(f"#SBATCH {line}\n" for line in lines)


def common_lines(opts):
    out = []
    if opts.partition:
        out.append(f"--partition={opts.partition}")
    if opts.account:
        out.append(f"--account={opts.account}")
    for extra in opts.sbatch:
        extra = extra.strip()
        if extra.startswith("#SBATCH"):
            extra = extra[len("#SBATCH"):].strip()
        if not extra.startswith("-"):
            raise SlurmError(f"--sbatch {extra!r}: expected an sbatch option such as --qos=normal or --mem=8G")
        out.append(extra)
    return out


def write_scripts(slurm_dir, preset_name, reproduce_argv, tasks, opts):
    """Writes runs.sbatch (when there are tasks) and collect.sbatch; returns their paths.

    reproduce_argv: the command that starts `granmd reproduce PRESET --runs-dir ... --granmd ...`
    with every option a task and the collect job share (as a list of words)."""
    slurm_dir.mkdir(parents=True, exist_ok=True)
    logs = slurm_dir / "logs"
    logs.mkdir(exist_ok=True)
    base = " ".join(shlex.quote(w) for w in reproduce_argv)
    cpus = opts.cpus_per_run
    stamp = time.strftime("%Y-%m-%d %H:%M:%S")
    scripts = {}
    if tasks:
        array = f"0-{len(tasks) - 1}" + (f"%{opts.array_limit}" if opts.array_limit else "")
        lines = [f"--job-name=granmd-{preset_name}", f"--array={array}", "--ntasks=1",
                 f"--cpus-per-task={cpus}", f"--signal=TERM@{opts.signal_before}", "--requeue",
                 "--open-mode=append", f"--output={logs}/run-%A_%a.out"]
        if opts.time:
            lines.append(f"--time={opts.time}")
        lines += common_lines(opts)
        runs = "\n".join(f"  {shlex.quote(t)}" for t in tasks)
        text = f"""#!/bin/bash
{sbatch_header(lines)}
# Written by granmd reproduce {preset_name} --scheduler slurm on {stamp}.
# One task per run of the preset that was not finished then; a task may run any number of times:
# it starts the run, continues it from its checkpoint, or does nothing if it is finished.
runs=(
{runs}
)
run=${{runs[$SLURM_ARRAY_TASK_ID]}}
cpus=${{SLURM_CPUS_PER_TASK:-{cpus}}}
export OMP_NUM_THREADS=$cpus
echo "granmd task $SLURM_ARRAY_JOB_ID"_"$SLURM_ARRAY_TASK_ID: $run on $(hostname), $cpus CPU(s), restart ${{SLURM_RESTART_COUNT:-0}}, $(date '+%F %T')"
# srun: the run is a job step, which Slurm's --signal and scancel --signal reach
srun --ntasks=1 --cpus-per-task="$cpus" {base} --task "$run" --threads "$cpus"
rc=$?
if [ "$rc" -eq {REQUEUE_EXIT} ]; then
  # SIGTERM (the wall-time limit is near, or scancel --signal=TERM): granmd wrote a checkpoint.
  echo "granmd task: $run stopped with a checkpoint at $(date '+%F %T'); requeueing $SLURM_ARRAY_JOB_ID"_"$SLURM_ARRAY_TASK_ID"
  scontrol requeue "$SLURM_ARRAY_JOB_ID"_"$SLURM_ARRAY_TASK_ID" && exit 0
  echo "granmd task: scontrol requeue failed: submit runs.sbatch again to continue" >&2
fi
exit "$rc"
"""
        p = slurm_dir / "runs.sbatch"
        p.write_text(text)
        p.chmod(0o755)
        scripts["runs"] = p
    lines = [f"--job-name=granmd-{preset_name}-report", "--ntasks=1", f"--cpus-per-task={cpus}",
             f"--output={logs}/collect-%j.out"]
    if opts.collect_time or opts.time:
        lines.append(f"--time={opts.collect_time or opts.time}")
    lines += common_lines(opts)
    text = f"""#!/bin/bash
{sbatch_header(lines)}
# Written by granmd reproduce {preset_name} --scheduler slurm on {stamp}.
# After the array: each set's ensemble reduction, the figures and the report. Fails, naming them,
# if some runs of the preset are not finished (see granmd reproduce {preset_name} --status).
export OMP_NUM_THREADS=${{SLURM_CPUS_PER_TASK:-{cpus}}}
exec {base} --collect
"""
    p = slurm_dir / "collect.sbatch"
    p.write_text(text)
    p.chmod(0o755)
    scripts["collect"] = p
    return scripts


def sbatch(args):
    """Runs sbatch --parsable ARGS; returns the job id."""
    exe = shutil.which("sbatch")
    if exe is None:
        raise SlurmError("sbatch not found: is this a Slurm login node? (--dry-run writes the scripts "
                         "without submitting them)")
    r = subprocess.run([exe, "--parsable"] + [str(a) for a in args], capture_output=True, text=True)
    if r.returncode != 0:
        raise SlurmError(f"sbatch {' '.join(str(a) for a in args)} failed: {(r.stderr or r.stdout).strip()}")
    job = r.stdout.strip().split(";")[0]
    if not job.isdigit():
        raise SlurmError(f"sbatch printed {r.stdout.strip()!r}, not a job id")
    return job


def submit(slurm_dir, scripts, tasks, dry_run):
    """Submits the array and the dependent collect job; writes jobs.json. Returns its dict."""
    record = {"submitted": time.strftime("%Y-%m-%dT%H:%M:%S"), "tasks": list(tasks),
              "scripts": {k: str(v) for k, v in scripts.items()}}
    commands = []
    if "runs" in scripts:
        commands.append(["sbatch", "--parsable", str(scripts["runs"])])
    commands.append(["sbatch", "--parsable", "--dependency=afterany:<array job>" if "runs" in scripts else None,
                     str(scripts["collect"])])
    commands[-1] = [w for w in commands[-1] if w is not None]
    record["commands"] = [" ".join(c) for c in commands]
    if dry_run:
        return record
    array = sbatch([scripts["runs"]]) if "runs" in scripts else None
    collect_args = ([f"--dependency=afterany:{array}"] if array else []) + [scripts["collect"]]
    collect = sbatch(collect_args)
    record["array_job"] = array
    record["collect_job"] = collect
    tmp = slurm_dir / "jobs.json.tmp"
    tmp.write_text(json.dumps(record, indent=1) + "\n")
    tmp.replace(slurm_dir / "jobs.json")
    return record


def queue_states(slurm_dir):
    """{run label: Slurm state} of the tasks of the last submission still known to squeue
    (PENDING, RUNNING, REQUEUED, ...); {} without jobs.json or squeue."""
    try:
        record = json.loads((slurm_dir / "jobs.json").read_text())
    except (OSError, ValueError):
        return {}
    array = record.get("array_job")
    exe = shutil.which("squeue")
    if not array or exe is None:
        return {}
    try:
        r = subprocess.run([exe, "-h", "-r", "-j", str(array), "-o", "%i %T"], capture_output=True,
                           text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return {}
    if r.returncode != 0:
        return {}
    tasks = record.get("tasks", [])
    out = {}
    for line in r.stdout.splitlines():
        parts = line.split()
        if len(parts) != 2 or "_" not in parts[0]:
            continue
        idx = parts[0].split("_", 1)[1]
        if idx.isdigit() and int(idx) < len(tasks):
            out[tasks[int(idx)]] = parts[1]
    return out
