"""granmd.plot: every figure of the reproduction, and the report, from reduced directories.

    python3 -m granmd.plot RUN_OR_ENSEMBLE_DIR [MORE_DIRS ...] [--out FIG_DIR] [--times 50,150,300,500]
                           [--corner 600] [--velocity-corner 48] [--title TEXT] [--preset NAME]
                           [--no-report] [--no-pdf] [--only fig3_temperature,...]

Each DIR is a run directory or an ensemble directory reduced by `granmd analyze` (it holds
summary.json and the tables, in analysis.h5 and as CSV files and curves/; summary.json and the
CSV files alone, as under docs/figures/paper/ensembles/, will do). The first DIR is the primary
set: Figs. 1, 2, 4, 6, 8, the energy budget, vortices and clusters are drawn for it; Figs. 3, 5
and 7 overlay every DIR.
Each further DIR also gets its own figures in FIG_DIR/<sigma..._mu...>/. FIG_DIR defaults to
DIR/figures. The report (report.md, report.html, report.json) goes to FIG_DIR.

Reads only the analysis outputs (and trajectory.h5 frames for the snapshots); fits nothing.
Run it with Debian's /usr/bin/python3 (numpy, matplotlib, h5py). `granmd plot ARGS` forwards
its arguments here unchanged.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
import traceback
from pathlib import Path

from granmd.figures import atomic  # noqa: E402
from granmd.figures import figures as F  # noqa: E402
from granmd.figures import report as R  # noqa: E402
from granmd.figures.data import DataError, Reduced  # noqa: E402


def parse_times(text):
    if text is None or text == "":
        return None
    try:
        return [float(x) for x in text.replace(" ", "").split(",") if x]
    except ValueError:
        raise SystemExit(f"granmd plot: --times {text!r}: expected comma-separated numbers, e.g. 50,150,300,500") from None


def slug(red):
    if red.dimension == 3:
        return f"n{red.sigma:.2f}_mu{red.mu:.2f}_3d"
    return f"sigma{red.sigma:.2f}_mu{red.mu:.2f}"


def save(fig, out, stem, pdf=True):
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    atomic.savefig(fig, out / f"{stem}.png")
    if pdf:
        atomic.savefig(fig, out / f"{stem}.pdf")
    plt.close(fig)


def draw_all(reds, primary, out, args, only):
    made, failed = [], []
    for f in F.FIGURES:
        stem, caption = f.stem, f.caption_for(reds[primary].dimension)
        if only and stem not in only:
            continue
        t = time.time()
        try:
            fig = F.draw(stem, reds, primary, args.times, args.corner, args.velocity_corner)
            save(fig, out, stem, pdf=not args.no_pdf)
            made.append((stem, caption))
            if args.verbose:
                print(f"  {stem}: {time.time() - t:.1f} s", flush=True)
        except F.NotDrawn as e:  # does not apply to the data (vortices in 3D): not a failure
            print(f"granmd plot: {stem}: not drawn: {e}")
        except DataError as e:
            failed.append((stem, str(e)))
            print(f"granmd plot: {stem}: skipped: {e}", file=sys.stderr)
        except Exception as e:  # a figure that cannot be drawn must not stop the others
            failed.append((stem, repr(e)))
            print(f"granmd plot: {stem}: failed:", file=sys.stderr)
            traceback.print_exc()
    return made, failed


def main(argv=None):
    ap = argparse.ArgumentParser(prog="granmd plot", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", metavar="RUN_OR_ENSEMBLE_DIR",
                    help="directories reduced by granmd analyze; the first is the primary set")
    ap.add_argument("--out", help="figure directory (default: FIRST_DIR/figures)")
    ap.add_argument("--times", type=parse_times, default=None,
                    help="snapshot and distribution times, comma separated (default: the trajectory "
                         "frames and distribution times of the run)")
    ap.add_argument("--corner", type=float, default=600.0,
                    help="side of the density-snapshot corner in R1 (default 600; the whole box if smaller)")
    ap.add_argument("--velocity-corner", type=int, default=48,
                    help="boxes per side of the velocity-field corner (default 48; the whole lattice if smaller)")
    ap.add_argument("--title", default=None, help="report title")
    ap.add_argument("--preset", default=None, help="preset name, for the report")
    ap.add_argument("--no-report", action="store_true", help="figures only")
    ap.add_argument("--report-only", action="store_true",
                    help="no figures: only the report (it lists the figures already in FIG_DIR)")
    ap.add_argument("--no-pdf", action="store_true", help="PNG only")
    ap.add_argument("--only", default=None, help="comma-separated figure names (see docs/reproduce.md)")
    ap.add_argument("--verbose", "-v", action="store_true")
    args = ap.parse_args(argv)
    only = set(args.only.split(",")) if args.only else None
    if only:
        unknown = only - set(F.BY_STEM)
        if unknown:
            raise SystemExit(f"granmd plot: --only: unknown figure(s) {', '.join(sorted(unknown))}; known: "
                             + ", ".join(F.BY_STEM))
    try:
        reds = [Reduced(d) for d in args.dirs]
    except DataError as e:
        print(f"granmd plot: error: {e}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else reds[0].dir / "figures"
    try:  # a read-only run directory: one line, not a traceback per figure
        out.mkdir(parents=True, exist_ok=True)
        if not os.access(out, os.W_OK | os.X_OK):
            raise PermissionError(13, "Permission denied")
    except OSError as e:
        print(f"granmd plot: error: cannot write the figures to {out}: {e.strerror} (a read-only "
              "directory? give --out DIR elsewhere)", file=sys.stderr)
        return 2
    t_start = time.time()
    made, failed = ([], []) if args.report_only else draw_all(reds, 0, out, args, only)
    set_dirs = {}
    for i in range(1, len(reds)):
        sub = slug(reds[i])
        if sub in set_dirs.values() or sub == slug(reds[0]):
            sub = f"{sub}_{i}"
        # per-set figures: this set as the primary, drawn alone
        if not args.report_only:
            failed += draw_all([reds[i]], 0, out / sub, args, only)[1]
        set_dirs[reds[i].short_label] = sub
    if not args.report_only:
        print(f"granmd plot: {len(made)} figures in {out} ({time.time() - t_start:.1f} s)")
    if not args.no_report:
        # A reduction that lacks what a verdict reads (a table or column) is an input error: named,
        # exit status 2, and no report is written (a report missing rows would read as complete).
        try:
            sets = [R.SetReport(r) for r in reds]
        except DataError as e:
            print(f"granmd plot: error: the report cannot be written: {e} (redo the reduction with "
                  "granmd analyze)", file=sys.stderr)
            return 2
        title = args.title or ("granmd reproduction report" + (f": preset {args.preset}" if args.preset else ""))
        absent = F.not_drawn(reds, 0)   # figures that do not apply (vortices in 3D), with the reason
        d = reds[0].dimension
        present = [(f.stem, f.caption_for(d)) for f in F.FIGURES
                   if f.stem not in absent and (out / f"{f.stem}.png").is_file()]
        path = R.build(sets, out, present, title, preset=args.preset, set_figure_dirs=set_dirs,
                       not_drawn=[(stem, F.BY_STEM[stem].caption_for(d), why) for stem, why in absent.items()])
        print(f"granmd plot: report: {path}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
