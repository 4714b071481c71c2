"""The analysis classes (granmd.Lengths, StructureFactor, VelocityDistribution, Vortices,
Clusters) against the CLI's own frame files, bit for bit, for every input kind: (box, points)
from a run's trajectory (its in-situ frame files), and a GSD file written by the gsd package read
back as a gsd.hoomd Frame, as an MDAnalysis Universe, and as a freud-like box with points
(`granmd analyze FILE` writes the reference). And their parameters and inputs checked, naming
what is wrong. Run by ctest (python.test_api_analysis) with PYTHONPATH=python, GRANMD_BINARY.
"""
from __future__ import annotations

import os
import subprocess
import warnings
from pathlib import Path

import h5py
import numpy as np
import pytest

import granmd

SOURCE = Path(__file__).resolve().parents[2]
BINARY = os.environ.get("GRANMD_BINARY", str(SOURCE / "build" / "granmd"))
TINY = ["system.n_particles=2000", "initial.relax_time=2", "run.duration=20",
        "output.trajectory_times=[10,20]", "analysis.distribution_times=[10,20]",
        "output.progress=never", "run.threads=1"]
CLASSES = [granmd.Lengths, granmd.StructureFactor, granmd.VelocityDistribution, granmd.Vortices,
           granmd.Clusters]
# Each class's named properties and the frame-file dataset each one reads: a wrong mapping fails.
PROPERTIES = {
    granmd.Lengths: {"r": "psi/correlation/r", "psi_correlation": "psi/correlation/C",
                     "u_correlation": "u/correlation/C", "psi_L_quarter": "psi/correlation/L_0.25",
                     "psi_L_half": "psi/correlation/L_0.5", "psi_L_zero": "psi/correlation/L_zero",
                     "u_L_quarter": "u/correlation/L_0.25", "u_L_half": "u/correlation/L_0.5",
                     "u_L_zero": "u/correlation/L_zero", "lattice": "frame/M", "cell_side": "frame/cell_side",
                     "box_length": "frame/L", "time": "frame/time", "mean_count": "frame/mean_count"},
    granmd.StructureFactor: {"k": "psi/structure_factor/k", "psi_S": "psi/structure_factor/S",
                             "u_S": "u/structure_factor/S", "psi_porod_p": "psi/structure_factor/porod_p",
                             "u_porod_p": "u/structure_factor/porod_p",
                             "psi_porod_p_stderr": "psi/structure_factor/porod_p_stderr"},
    granmd.VelocityDistribution: {"T": "velocity/stats/T", "kurtosis": "velocity/stats/kurtosis",
                                  "kurtosis_x": "velocity/stats/kurtosis_x", "kurtosis_y": "velocity/stats/kurtosis_y",
                                  "tail_weight": "velocity/stats/tail_weight", "chi2": "velocity/stats/chi2",
                                  "samples": "velocity/stats/samples", "c": "velocity/histogram/c",
                                  "f_c": "velocity/histogram/f_c", "f_MB_c": "velocity/histogram/f_MB_c",
                                  "v": "velocity/histogram/v", "f_v": "velocity/histogram/f_v",
                                  "f_MB_v": "velocity/histogram/f_MB_v"},
    granmd.Vortices: {"plus": "vortices/plus", "minus": "vortices/minus", "other": "vortices/other",
                      "skipped": "vortices/skipped", "plaquettes": "vortices/plaquettes",
                      "density_plus": "vortices/density_plus", "valid_area": "vortices/valid_area"},
    granmd.Clusters: {"sizes": "clusters/size", "counts": "clusters/count", "n_clusters": "clusters/clusters",
                      "largest": "clusters/largest", "mean_size": "clusters/mean_size",
                      "weight_mean_size": "clusters/weight_mean_size", "cut": "clusters/cut"},
}


def frame_file(path):
    """{"table/name": value} of every dataset of a frame file."""
    out = {}
    with h5py.File(path) as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def assert_equals_frame_file(obj, cli):
    """Every dataset of the class's tables in the CLI file equals the class's, exactly, and so do
    its named properties. Returns how many numbers were compared."""
    compared = 0
    for table, t in obj.tables.items():
        mine = {**t["scalars"], **t["columns"]}
        theirs = {k.rpartition("/")[2]: v for k, v in cli.items() if k.rpartition("/")[0] == table}
        assert set(mine) == set(theirs), table
        for name, value in theirs.items():
            np.testing.assert_array_equal(np.asarray(mine[name], float), np.asarray(value, float),
                                          err_msg=f"{table}/{name}")
            compared += np.size(value)
    for prop, dataset in PROPERTIES[type(obj)].items():
        if dataset.startswith("vortices") and obj.dimension == 3:
            continue
        np.testing.assert_array_equal(np.asarray(getattr(obj, prop), float), np.asarray(cli[dataset], float),
                                      err_msg=f"{type(obj).__name__}.{prop}")
    return compared


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("api") / "run"
    cmd = [BINARY, "run", str(SOURCE / "configs" / "demo.toml"), "--out", str(out)]
    for s in TINY:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return out


def trajectory_frame(run, k):
    with h5py.File(run / "trajectory.h5") as f:
        p = f["particles/all"]
        return (p["position/value"][k], p["velocity/value"][k], float(p["box/edges"][0]),
                float(p["position/time"][k]), int(p["position/step"][k]))


def test_each_class_equals_the_in_situ_frame_files_of_a_run(run_dir):
    for k in (0, 1):
        x, v, L, t, step = trajectory_frame(run_dir, k)
        cli = frame_file(run_dir / "analysis" / f"frame_{step:012d}.h5")
        compared = 0
        for cls in CLASSES:
            obj = cls().compute((L, x), velocities=v, time=t)
            assert obj.compute((L, x), velocities=v, time=t) is obj  # compute returns self
            compared += assert_equals_frame_file(obj, cli)
        assert compared > 300


class FreudLikeBox:
    """A stand-in for freud.box.Box (freud is not packaged for Debian's python3): the attributes
    granmd reads, duck typed."""

    def __init__(self, L, dimensions):
        self.Lx = self.Ly = L
        self.Lz = L if dimensions == 3 else 0.0
        self.xy = self.xz = self.yz = 0.0
        self.is2D = dimensions == 2


def gsd_open(path, mode):
    import gsd.hoomd

    try:  # gsd >= 3 takes "w"/"r"; gsd 2 (Debian 12) "wb"/"rb"
        return gsd.hoomd.open(str(path), mode)
    except ValueError:
        return gsd.hoomd.open(str(path), mode + "b")


def write_gsd(path, dimensions, n=1500, L=60.0):
    """Two frames of random float32 positions in HOOMD's centred box and velocities, with
    granmd's time log, written by the gsd package."""
    import gsd.hoomd

    rng = np.random.default_rng(7 + dimensions)
    with gsd_open(path, "w") as f:
        for k, step in enumerate([0, 500]):
            s = gsd.hoomd.Frame() if hasattr(gsd.hoomd, "Frame") else gsd.hoomd.Snapshot()
            s.configuration.step = step
            s.configuration.dimensions = dimensions
            s.configuration.box = [L, L, L if dimensions == 3 else 0, 0, 0, 0]
            s.particles.N = n
            pos = rng.uniform(-L / 2, L / 2, (n, 3))
            vel = rng.normal(scale=1 + k, size=(n, 3))
            if dimensions == 2:
                pos[:, 2] = vel[:, 2] = 0
            s.particles.position = pos.astype(np.float32)
            s.particles.velocity = vel.astype(np.float32)
            s.log["granmd/time"] = np.array([0.25 * step])
            f.append(s)
    return L


@pytest.mark.parametrize("dimensions", [2, 3])
def test_gsd_frames_mdanalysis_and_freud_boxes_equal_granmd_analyze(tmp_path, dimensions):
    traj = tmp_path / f"random{dimensions}d.gsd"
    L = write_gsd(traj, dimensions)
    out = tmp_path / "posthoc"
    r = subprocess.run([BINARY, "analyze", str(traj), "--out", str(out), "--set", "analysis.cell_side=5"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import MDAnalysis as mda
        universe = mda.Universe(str(traj))
    classes = [c for c in CLASSES if not (c is granmd.Vortices and dimensions == 3)]
    with gsd_open(traj, "r") as f:
        for k, frame in enumerate(f):
            step = int(frame.configuration.step)
            cli = frame_file(out / "analysis" / f"frame_{step:012d}.h5")
            universe.trajectory[k]
            pos, vel = frame.particles.position, frame.particles.velocity
            if dimensions == 2:
                pos, vel = pos[:, :2], vel[:, :2]
            inputs = {
                "gsd frame": (frame, {}),
                "MDAnalysis": (universe, {"velocities": vel, "time": 0.25 * step}),
                "freud box": ((FreudLikeBox(L, dimensions), pos), {"velocities": vel, "time": 0.25 * step}),
                "GSD box list": (([L, L, L if dimensions == 3 else 0, 0, 0, 0], pos),
                                 {"velocities": vel, "time": 0.25 * step, "origin": -L / 2}),
            }
            for name, (system, kw) in inputs.items():
                for cls in classes:
                    obj = cls(cell_side=5) if cls in (granmd.Lengths, granmd.StructureFactor, granmd.Vortices) else cls()
                    obj.compute(system, **kw)
                    assert obj.dimension == dimensions, name
                    assert assert_equals_frame_file(obj, cli) > 0, (name, cls)
    if dimensions == 3:
        with pytest.raises(ValueError, match="not measured in 3D"):
            granmd.Vortices().compute(frame)


def test_the_u_field_needs_velocities_and_psi_does_not(run_dir):
    x, v, L, t, step = trajectory_frame(run_dir, 1)
    cli = frame_file(run_dir / "analysis" / f"frame_{step:012d}.h5")
    lengths = granmd.Lengths().compute((L, x))
    np.testing.assert_array_equal(lengths.psi_correlation, cli["psi/correlation/C"])
    assert lengths.psi_L_quarter == cli["psi/correlation/L_0.25"]
    with pytest.raises(AttributeError, match="needs velocities"):
        _ = lengths.u_L_quarter
    with pytest.raises(ValueError, match="no velocities"):
        granmd.VelocityDistribution().compute((L, x))
    with pytest.raises(AttributeError, match="call compute"):
        _ = granmd.Lengths().psi_L_quarter


@pytest.mark.parametrize("make, message", [
    (lambda: granmd.Lengths(lattice=-5), "lattice = -5"),
    (lambda: granmd.Lengths(lattice=3.5), "lattice = 3.5"),
    (lambda: granmd.Lengths(lattice=1), "lattice = 1"),
    (lambda: granmd.Lengths(lattice=True), "lattice = True"),
    (lambda: granmd.StructureFactor(lattice="8"), "lattice = '8'"),
    (lambda: granmd.Vortices(lattice=float("nan")), "lattice = nan"),
    (lambda: granmd.Lengths(cell_side=float("inf")), "cell_side = inf"),
    (lambda: granmd.Lengths(cell_side=-1), "cell_side = -1"),
    (lambda: granmd.Clusters(cut=float("nan")), "cut = nan"),
    (lambda: granmd.Clusters(cut=0), "cut = 0"),
])
def test_bad_parameters_are_value_errors_naming_them(make, message):
    with pytest.raises(ValueError, match=message.replace(".", r"\.")):
        make()


@pytest.mark.parametrize("call, error, message", [
    (lambda x, v, L: granmd.Lengths().compute((L, np.where(np.arange(len(x))[:, None] == 5, 1e300, x))),
     ValueError, r"positions\[:, 0\]: row 5 is 1e\+300"),
    (lambda x, v, L: granmd.Lengths().compute((L, np.where(np.arange(len(x))[:, None] == 5, np.nan, x))),
     ValueError, "positions: not all finite"),
    (lambda x, v, L: granmd.Lengths().compute((L, x), time=float("nan")), ValueError, "time = nan"),
    (lambda x, v, L: granmd.VelocityDistribution().compute((L, x), velocities=np.full_like(v, np.inf)),
     ValueError, "velocities: not all finite"),
    (lambda x, v, L: granmd.Clusters(cut=L / 2).compute((L, x)), ValueError, "cut = .*L/2"),
    (lambda x, v, L: granmd.VelocityDistribution().compute((1.5, x * 1.5 / L), velocities=v), ValueError,
     "VelocityDistribution: box side L = 1.5 < 2"),
    (lambda x, v, L: granmd.Lengths(lattice=10 * int(L)).compute((L, x)), ValueError, "M = "),
    (lambda x, v, L: granmd.Lengths().compute(((L, L / 2), x)), ValueError, "square box"),
    (lambda x, v, L: granmd.Lengths().compute((L, x, v)), ValueError, r"\(box, points\)"),
    (lambda x, v, L: granmd.Lengths().compute(x), TypeError, "system: expected"),
    (lambda x, v, L: granmd.analyze_frame(x, v, L, lattice=-5), ValueError, "lattice = -5"),
    (lambda x, v, L: granmd.analyze_frame(x, v, L, lattice=3.5), ValueError, "lattice = 3.5"),
    (lambda x, v, L: granmd.analyze_frame(x, v, L, time=float("nan")), ValueError, "time = nan"),
    (lambda x, v, L: granmd.analyze_frame(x * 1e300, v, L), ValueError, "box lengths"),
    (lambda x, v, L: granmd.analyze_frame(x, v, 57.7, cluster_cut=30), ValueError, "cluster_cut = 30"),
])
def test_bad_inputs_are_refused_naming_them(run_dir, call, error, message):
    x, v, L, _, _ = trajectory_frame(run_dir, 0)
    with pytest.raises(error, match=message):
        call(x, v, L)


def test_a_tilted_freud_box_is_refused(run_dir):
    x, v, L, _, _ = trajectory_frame(run_dir, 0)
    box = FreudLikeBox(L, 2)
    box.xy = 0.1
    with pytest.raises(ValueError, match="tilted"):
        granmd.Lengths().compute((box, x - L / 2))


def test_every_public_name_has_a_docstring_compiled_ones_too():
    core = granmd._core()
    missing = []
    for cls in CLASSES + [granmd.Simulation]:
        for name in dir(cls):
            if name.startswith("_"):  # the class docstring documents the constructor
                continue
            member = getattr(cls, name)
            if not (getattr(member, "__doc__", None) or "").strip():
                missing.append(f"{cls.__name__}.{name}")
    for cls in (core.Simulation, core.TrajectoryWriter):
        for name in dir(cls):
            if name.startswith("_"):
                continue
            doc = getattr(getattr(cls, name), "__doc__", None) or ""
            # pybind11 prefixes a method's docstring with its signature; the text must follow it
            if not doc.strip() or doc.strip().endswith(")") or doc.strip().endswith("None"):
                missing.append(f"_granmd.{cls.__name__}.{name}")
    for f in (core.analyze_frame, core.analyze_frame3, core.wrap_into_box, granmd.analyze_frame,
              granmd.TrajectoryWriter):
        if len((f.__doc__ or "").strip().splitlines()) < 3:
            missing.append(f.__name__)
    assert not missing, missing


def test_mdanalysis_velocities_and_atom_groups_are_read_from_the_frame(run_dir):
    """An in-memory MDAnalysis Universe with velocities (float32, as MDAnalysis keeps them): its
    Universe and its AtomGroup give the analysis of the same float32 arrays as (box, points)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import MDAnalysis as mda
    x, v, L, t, _ = trajectory_frame(run_dir, 1)
    u = mda.Universe.empty(len(x), trajectory=True, velocities=True)
    u.atoms.positions = np.c_[x, np.zeros(len(x))].astype(np.float32)
    u.atoms.velocities = np.c_[v, np.zeros(len(v))].astype(np.float32)
    u.trajectory.ts.dimensions = [L, L, L, 90, 90, 90]
    u.trajectory.ts.time = t
    x32, v32 = x.astype(np.float32), v.astype(np.float32)
    for system in (u, u.atoms):
        mine = granmd.VelocityDistribution().compute(system)
        ref = granmd.VelocityDistribution().compute((L, x32), velocities=v32, time=t)
        assert mine.T == ref.T and mine.time == np.float32(t)
        np.testing.assert_array_equal(mine.f_c, ref.f_c)
        lengths = granmd.Lengths().compute(system)
        np.testing.assert_array_equal(lengths.u_correlation,
                                      granmd.Lengths().compute((L, x32), velocities=v32).u_correlation)
    u.trajectory.ts.dimensions = [L, L, L, 90, 90, 80]
    with pytest.raises(ValueError, match="only orthogonal boxes"):
        granmd.Lengths().compute(u)


@pytest.mark.parametrize("dimensions", [2, 3])
def test_every_scalar_property_is_a_described_frame_number(dimensions):
    """The classes name their properties for users (box_length, psi_L_quarter, ...); where each
    reads from is the frame file's (table, name), which the C++ descriptors state once
    (_granmd.observables). A scalar property whose number is renamed or dropped there fails
    here, instead of reading a stale name."""
    rng = np.random.default_rng(11)
    L, n = 40.0, 400
    x = rng.uniform(0, L, (n, dimensions))
    v = rng.normal(size=(n, dimensions))
    from granmd import _granmd
    described = {(o["table"], o["name"]) for o in _granmd.observables(dimensions)}
    classes = [granmd.Lengths, granmd.StructureFactor, granmd.VelocityDistribution,
               granmd.Clusters] + ([granmd.Vortices] if dimensions == 2 else [])
    checked = 0
    for cls in classes:
        measured = cls().compute((L, x), velocities=v)
        for name in dir(cls):
            prop = getattr(cls, name)
            if not (isinstance(prop, property) and hasattr(prop.fget, "frame_entry")):
                continue
            table, column = prop.fget.frame_entry
            assert table in measured._raw["tables"], f"{cls.__name__}.{name}: no table {table}"
            tab = measured._raw["tables"][table]
            assert column in tab["scalars"] or column in tab["columns"], f"{cls.__name__}.{name}"
            if column in tab["scalars"]:
                checked += 1
                assert (table, column) in described, f"{cls.__name__}.{name}: {table}/{column}"
    assert checked >= (50 if dimensions == 2 else 40)
