"""Where every run of a preset stands (`granmd reproduce PRESET --status`), from the run
directories alone, whoever runs them (--jobs on this machine, Slurm, by hand).

A run is
- done      finished to the preset's duration (reproduce's own rule: timing.json, thermo.csv);
- running   its progress.json says "running" and was rewritten within three of its intervals
            (+ 60 s of slack for a slow file system); on this host, its pid must be alive too;
- partial   started but not running: a checkpoint or a partial thermo log (killed, stopped by a
            signal, or out of wall time); `granmd reproduce` or the next Slurm task continues it;
- missing   no run directory (or an empty one);
- conflict  a directory whose config.toml is another run (reproduce refuses it).
With a Slurm submission (RUNS_DIR/<preset>/slurm/jobs.json) and squeue on PATH, the queue state
of each run's task is shown beside it (PENDING, RUNNING, ...).
"""
from __future__ import annotations

import json
import math
import os
import socket
import time
from pathlib import Path

STALE_SLACK_SECONDS = 60.0


def read_json(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def pid_alive(pid):
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, ValueError, TypeError, OverflowError):
        return True
    return True


def run_size(run):
    """(N, first step, last step) the preset asks of a run (from its expected configuration)."""
    try:
        dt = float(run.value("integrator.dt"))
        n = int(run.value("system.n_particles"))
        relax = float(run.value("initial.relax_time") or 0.0)
    except (TypeError, ValueError):
        return 0, 0, 0
    if not (dt > 0):
        return n, 0, 0
    return n, -round(relax / dt), round(run.duration / dt)


def status_of(run, now=None, host=None):
    """A dict: label, state, t, t_end, rate (particle-steps/s), eta_s, left (particle-steps), note."""
    from granmd.reproduce_plan import ReproduceError, run_progress

    now = time.time() if now is None else now
    host = socket.gethostname() if host is None else host
    n, first, last = run_size(run)
    row = {"run": run.label, "state": "missing", "t": None, "t_end": run.duration, "rate": None,
           "eta_s": None, "left": n * (last - first), "note": ""}
    try:
        kind, why = run.state()
    except ReproduceError as e:
        row.update(state="conflict", note=str(e), left=0)
        return row
    d = run.dir
    if kind == "missing":
        return row
    if kind == "finished":
        timing = read_json(d / "timing.json") or {}
        row.update(state="done", t=run.duration, eta_s=0.0, left=0,
                   rate=timing.get("particle_steps_per_second"))
        return row
    # the time reached: the later of progress.json (every ~30 s) and the partial thermo log's
    # last row (every thermo_every; the fresher one for a run that was killed)
    progress = read_json(d / "progress.json")
    try:
        dt = float(run.value("integrator.dt"))
    except (TypeError, ValueError):
        dt = 0.0
    step = None
    if progress and isinstance(progress.get("step"), int):
        step = progress["step"]
    p = run_progress(d)
    if p is not None and dt > 0:
        step = max(step if step is not None else -(2**62), round(p[1] / dt))
    if step is not None and dt > 0:
        row["t"] = step * dt
    if step is not None:
        row["left"] = n * max(0, last - step)
    running = False
    if progress and progress.get("state") == "running":
        age = now - float(progress.get("updated_unix", 0))
        limit = 3 * float(progress.get("interval_seconds", 30)) + STALE_SLACK_SECONDS
        running = age <= limit
        if running and progress.get("host") == host and not pid_alive(progress.get("pid")):
            running = False
            row["note"] = f"its process {progress.get('pid')} is gone"
        elif not running:
            row["note"] = f"no progress for {format_duration(age)}"
    if running:
        row.update(state="running", rate=progress.get("particle_steps_per_second"),
                   eta_s=progress.get("eta_seconds"))
        row["note"] = f"on {progress.get('host')}, pid {progress.get('pid')}"
    else:
        row["state"] = "partial"
        if not row["note"]:
            row["note"] = why
    return row


def format_duration(s):
    if s is None or not math.isfinite(s):
        return "-"
    s = max(0, int(round(s)))
    if s >= 86400:
        return f"{s // 86400} d {s % 86400 // 3600} h"
    if s >= 3600:
        return f"{s // 3600} h {s % 3600 // 60:02d} min"
    if s >= 60:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s} s"


def format_rate(r):
    return "-" if r is None or not (r > 0) else f"{r:.3g}"


def table(rows, queue=None):
    """The status table as text, one line per run, and a summary line."""
    queue = queue or {}
    head = ["run", "state", "t reached", "particle-steps/s", "ETA", "queue", "note"]
    body = []
    for r in rows:
        t = "-" if r["t"] is None else f"{r['t']:.4g} of {r['t_end']:g}"
        body.append([r["run"], r["state"], t, format_rate(r["rate"]), format_duration(r["eta_s"])
                     if r["state"] == "running" else ("-" if r["state"] != "done" else "0 s"),
                     queue.get(r["run"], "-"), r["note"]])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    lines = ["  ".join(str(x).ljust(w) for x, w in zip(line, widths)).rstrip() for line in [head] + body]
    counts = {k: sum(1 for r in rows if r["state"] == k) for k in ("done", "running", "partial", "missing", "conflict")}
    summary = f"{len(rows)} run(s): " + ", ".join(f"{v} {k}" for k, v in counts.items() if v or k in ("done", "running"))
    left = sum(r["left"] for r in rows if r["state"] != "done")
    rate = sum(r["rate"] or 0 for r in rows if r["state"] == "running")
    if left > 0:
        summary += f"; {left:.3g} particle-steps left"
        if rate > 0:
            summary += (f", {format_duration(left / rate)} at the running runs' combined "
                        f"{rate:.3g} particle-steps/s")
    return "\n".join(lines + [summary])

