"""MDAnalysis 2.11 and granmd's H5MD: the run's own trajectory.h5 (a 2D box) is refused ("only
supports 3-dimensional simulation boxes"); `granmd export --format h5md --h5md-box 3d` writes the
flavour it opens, and it sees the run's positions, velocities, box, ids, steps and times.

MDAnalysis reads coordinates into float32: positions and velocities must equal the float32
rounding of trajectory.h5's float64 exactly. The flavour has no unit attributes on what MDAnalysis
reads (it refuses R1 and tau), so it is opened with convert_units=False, as MDAnalysis asks for
files without units. MDAnalysis takes no topology from H5MD: the trajectory is loaded into an
empty Universe of N atoms (rows are granmd's ids 0..N-1, particles/all/id).
"""
from __future__ import annotations

import numpy as np
import pytest


def test_the_runs_own_2d_trajectory_is_refused_by_mdanalysis(run_dir):
    from MDAnalysis.coordinates.H5MD import H5MDReader

    with pytest.raises(ValueError, match="only supports 3-dimensional simulation boxes"):
        H5MDReader(str(run_dir / "trajectory.h5"))


def test_mdanalysis_reads_the_3d_box_flavour(exports, reference):
    import MDAnalysis as mda

    r = reference
    n = r.position.shape[1]
    u = mda.Universe.empty(n, trajectory=True)
    u.load_new(str(exports["h5md"]), format="H5MD", convert_units=False)
    assert u.trajectory.n_frames == len(r.step)
    for f, ts in enumerate(u.trajectory):
        np.testing.assert_array_equal(ts.dimensions, np.float32([r.L, r.L, 1.0, 90, 90, 90]))
        assert ts.time == r.time[f]
        assert ts.data["step"] == r.step[f]
        np.testing.assert_array_equal(ts.positions[:, :2], r.position[f].astype(np.float32))
        np.testing.assert_array_equal(ts.velocities[:, :2], r.velocity[f].astype(np.float32))
        assert np.all(ts.positions[:, 2] == 0) and np.all(ts.velocities[:, 2] == 0)
        assert ts.data["dissipated_energy"] >= 0


def test_h5py_sees_the_runs_float64_values_in_the_flavour(exports, reference):
    import h5py

    r = reference
    with h5py.File(exports["h5md"], "r") as f:
        np.testing.assert_array_equal(f["particles/all/position/value"][:, :, :2], r.position)
        np.testing.assert_array_equal(f["particles/all/velocity/value"][:, :, :2], r.velocity)
        np.testing.assert_array_equal(f["particles/all/position/time"][()], r.time)
        np.testing.assert_array_equal(f["particles/all/id"][()], np.arange(r.position.shape[1]))
