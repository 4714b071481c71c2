"""granmd.reproduce's runs done here (--scheduler local): `granmd run` processes, --jobs at a time.

Each run's output goes to DIR/<preset>/logs/<set>-seed<seed>.log; one line every --progress-every
seconds says where the runs in progress stand (their thermo.csv.partial). A SIGTERM or SIGINT to
reproduce is passed on to the runs, which checkpoint and stop; reproduce then exits 128 + signal,
and the next reproduce continues them.
"""
from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

from granmd.reproduce_plan import run_progress


class LocalRuns:
    """The child processes of one reproduce: the runs (`run_all`) and the analyses (`run_cmd`).

    granmd: the binary; base: DIR/<preset>; log: the reproduce log's writer (one line);
    threads, jobs, progress_every: the options of the same names (0 threads: granmd's default).
    """

    def __init__(self, granmd, base, log, threads, jobs, progress_every):
        self.granmd = granmd
        self.base = Path(base)
        self.log = log
        self.threads = threads
        self.jobs = jobs
        self.progress_every = progress_every
        self.children = []

    def terminate(self, signum, frame):
        for p in self.children:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in self.children:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        self.log(f"stopped by signal {signum}: the runs in progress continue from their last "
                 "checkpoint when you run this again")
        sys.exit(128 + signum)

    def run_cmd(self, cmd, log_file=None, echo=True):
        """Runs a command; its output goes to log_file (and to stdout when echo). Returns rc."""
        if log_file:
            Path(log_file).parent.mkdir(parents=True, exist_ok=True)
        out = open(log_file, "a", encoding="utf-8") if log_file else None
        try:
            if out:
                out.write("$ " + " ".join(cmd) + "\n")
                out.flush()
            p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                 errors="replace")
            self.children.append(p)
            for line in p.stdout:
                if out:
                    out.write(line)
                if echo:
                    sys.stdout.write("    " + line)
                    sys.stdout.flush()
            return p.wait()
        finally:
            if out:
                out.close()

    def run_log(self, r):
        d = self.base / "logs"
        d.mkdir(parents=True, exist_ok=True)
        return d / f"{r.set}-seed{r.seed}.log"

    def run_all(self, todo):
        """Runs the pending runs, --jobs at a time; returns [(run, rc)] of the failures."""
        failed = []
        pending = list(todo)
        active = []  # (run, popen, start, logfile handle)
        n_total = len(todo)
        done = 0
        last_report = time.time()
        started_at = {}  # run label -> (wall time, fraction) when first seen running
        while pending or active:
            while pending and len(active) < max(1, self.jobs):
                r, kind, why = pending.pop(0)
                # a rerun's granmd run --force replaces its own files; the reason is logged
                cmd = r.command(self.granmd, kind, self.threads)
                self.log(f"[{kind:7s}] {r.label}: {why}")
                self.log("          " + " ".join(cmd))
                r.dir.parent.mkdir(parents=True, exist_ok=True)
                lf = open(self.run_log(r), "a", encoding="utf-8")
                lf.write("$ " + " ".join(cmd) + "\n")
                lf.flush()
                proc = subprocess.Popen(cmd, stdout=lf, stderr=subprocess.STDOUT)
                self.children.append(proc)
                active.append((r, proc, time.time(), lf))
            time.sleep(0.2)
            if self.progress_every > 0 and time.time() - last_report >= self.progress_every:
                self.report_progress(active, started_at)
                last_report = time.time()
            still = []
            for r, proc, t0, lf in active:
                rc = proc.poll()
                if rc is None:
                    still.append((r, proc, t0, lf))
                    continue
                lf.close()
                done += 1
                if rc == 0:
                    self.log(f"[done]    {r.label} in {time.time() - t0:.0f} s ({done}/{n_total})")
                else:
                    failed.append((r, rc))
                    self.log(f"[failed]  {r.label}: exit code {rc} ({done}/{n_total})")
            active = still
        return failed

    def report_progress(self, active, started_at):
        """One line per report: each run in progress with its fraction, t and an ETA from its
        own rate since this reproduce first saw it running (a restarted run starts part way)."""
        parts = []
        for r, _proc, _t0, _lf in active:
            p = run_progress(r.dir)
            if p is None:
                parts.append(f"{r.label} starting")
                continue
            fraction, t, t_end = p
            now = time.time()
            t_first, f_first = started_at.setdefault(r.label, (now, fraction))
            eta = ""
            if fraction > f_first and now > t_first:
                left = (1 - fraction) * (now - t_first) / (fraction - f_first)
                eta = f", ETA {format_seconds(left)}"
            parts.append(f"{r.label} {100 * fraction:.0f}% (t = {t:.4g} of {t_end:.4g}{eta})")
        if parts:
            self.log("[running] " + " | ".join(parts))


def format_seconds(s):
    s = max(0, int(round(s)))
    return f"{s // 3600} h {s % 3600 // 60:02d} min" if s >= 3600 else (f"{s // 60} min {s % 60:02d} s" if s >= 60 else f"{s} s")
