"""granmd's GSD export opened by gsd 5 (HOOMD's own reader), OVITO and MDAnalysis 2.11: each sees
the run's box, frames, steps, times, positions and velocities as trajectory.h5 holds them.

GSD stores float32 (HOOMD's precision) and a box centred on the origin: positions are granmd's
x - L/2 rounded to float32, so they are compared within one float32 rounding of a coordinate of
size L (|dx| <= L 2^-24 ~ 5e-6 R1 here, taken periodically); velocities must equal the float32
rounding of granmd's float64 exactly.
"""
from __future__ import annotations

import numpy as np

F32_POSITION = 2.0 ** -24  # relative rounding of float32, times L below


def periodic_gap(a, b, L):
    d = a - b
    return np.abs(d - L * np.round(d / L))


def test_gsd_reads_every_frame(exports, reference):
    import gsd.hoomd

    r = reference
    with gsd.hoomd.open(str(exports["gsd"]), "r") as t:
        assert len(t) == len(r.step)
        for f, frame in enumerate(t):
            assert frame.configuration.dimensions == 2
            assert list(frame.configuration.box) == [np.float32(r.L), np.float32(r.L), 0, 0, 0, 0]
            assert frame.configuration.step == r.step[f]
            assert frame.log["granmd/time"][0] == r.time[f]
            assert frame.particles.N == r.position.shape[1]
            pos = frame.particles.position.astype(np.float64)
            assert np.all(pos[:, 2] == 0)
            assert periodic_gap(pos[:, :2] + r.L / 2, r.position[f], r.L).max() <= r.L * F32_POSITION
            np.testing.assert_array_equal(frame.particles.velocity[:, :2], r.velocity[f].astype(np.float32))
            assert np.all(frame.particles.velocity[:, 2] == 0)
            # unwrapped positions agree: a fold at the edge moves one L from position to image
            unwrapped = pos[:, :2] + r.L / 2 + frame.particles.image[:, :2] * r.L
            np.testing.assert_allclose(unwrapped, r.position[f] + r.image[f] * r.L, rtol=0, atol=1e-4)
    assert np.any(r.image[-1] != 0)  # the counts are exercised


def test_ovito_reads_every_frame(exports, reference):
    from ovito.io import import_file

    r = reference
    pipeline = import_file(str(exports["gsd"]))
    assert pipeline.num_frames == len(r.step)
    for f in range(pipeline.num_frames):
        data = pipeline.compute(f)
        assert data.cell.is2D
        np.testing.assert_array_equal(np.diag(data.cell[:2, :2]), [np.float32(r.L)] * 2)
        np.testing.assert_allclose(data.cell[:2, 3], [-r.L / 2] * 2, rtol=0, atol=1e-5)  # HOOMD's centred origin
        assert data.attributes["Timestep"] == r.step[f]
        assert data.attributes["granmd/time"] == r.time[f]
        pos = np.asarray(data.particles.positions)
        assert len(pos) == r.position.shape[1]
        assert periodic_gap(pos[:, :2] + r.L / 2, r.position[f], r.L).max() <= r.L * F32_POSITION * 2
        np.testing.assert_array_equal(np.asarray(data.particles.velocities)[:, :2],
                                      r.velocity[f].astype(np.float32).astype(np.float64))


def test_mdanalysis_reads_every_frame_without_times_or_velocities(exports, reference):
    """What docs/file-formats.md says MDAnalysis's GSD reader shows: box, positions and the step
    (ts.data["step"]); ts.time is the frame index times dt (1 unless given), not granmd's t, which
    sits in log/granmd/time where MDAnalysis does not look; and no velocities."""
    import MDAnalysis as mda

    r = reference
    u = mda.Universe(str(exports["gsd"]))
    assert u.trajectory.n_frames == len(r.step)
    assert len(u.atoms) == r.position.shape[1]
    for f, ts in enumerate(u.trajectory):
        np.testing.assert_array_equal(ts.dimensions, np.float32([r.L, r.L, 0, 90, 90, 90]))
        assert ts.data["step"] == r.step[f]
        assert ts.time == f  # the frame index, whatever the run's time
        assert not ts.has_velocities
        pos = ts.positions.astype(np.float64)
        assert periodic_gap(pos[:, :2] + r.L / 2, r.position[f], r.L).max() <= r.L * F32_POSITION
    assert list(r.time) != list(range(len(r.time)))  # so the check above tells them apart
