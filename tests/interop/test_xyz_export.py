"""granmd's extended XYZ export opened by ASE, OVITO and MDAnalysis: the text holds every float64
exactly (shortest round-trip digits), so positions and velocities must equal trajectory.h5's bit
for bit (MDAnalysis: their float32 rounding, its storage; OVITO: within one ulp, its own text
parser lands one ulp off for about 10% of the numbers), with the cell, ids and times."""
from __future__ import annotations

import numpy as np


def test_ase_reads_positions_velocities_cell_and_times(exports, reference):
    import ase.io

    r = reference
    frames = ase.io.read(str(exports["xyz"]), index=":")
    assert len(frames) == len(r.step)
    for f, atoms in enumerate(frames):
        np.testing.assert_array_equal(atoms.cell.array, np.diag([r.L, r.L, 1.0]))
        assert list(atoms.pbc) == [True, True, False]
        assert atoms.info["Time"] == r.time[f] and atoms.info["Step"] == r.step[f]
        np.testing.assert_array_equal(atoms.arrays["id"], np.arange(len(atoms)))
        np.testing.assert_array_equal(atoms.positions[:, :2], r.position[f])
        assert np.all(atoms.positions[:, 2] == 0)
        # get_velocities() = momenta / masses, with X's mass 1: granmd's velocities exactly
        np.testing.assert_array_equal(atoms.get_masses(), 1.0)
        np.testing.assert_array_equal(atoms.get_velocities()[:, :2], r.velocity[f])
        ke = 0.5 * np.sum(r.velocity[f] ** 2)
        assert abs(atoms.get_kinetic_energy() - ke) <= 1e-12 * ke


def test_ovito_reads_positions_velocities_ids_and_cell(exports, reference):
    from ovito.io import import_file

    r = reference
    pipeline = import_file(str(exports["xyz"]))
    assert pipeline.num_frames == len(r.step)
    for f in range(pipeline.num_frames):
        data = pipeline.compute(f)
        np.testing.assert_array_equal(data.cell[:, :3], np.diag([r.L, r.L, 1.0]))
        assert list(data.cell.pbc) == [True, True, False]
        assert data.attributes["Time"] == r.time[f]
        assert data.attributes["Step"] == r.step[f]
        np.testing.assert_array_equal(np.asarray(data.particles.identifiers), np.arange(r.position.shape[1]))
        for actual, expected in ((data.particles.positions, r.position[f]), (data.particles.velocities, r.velocity[f])):
            gap = np.abs(np.asarray(actual)[:, :2] - expected)
            assert np.all(gap <= np.spacing(np.abs(expected))), gap.max()


def test_mdanalysis_reads_positions(exports, reference):
    import MDAnalysis as mda

    r = reference
    u = mda.Universe(str(exports["xyz"]), format="XYZ")
    assert u.trajectory.n_frames == len(r.step)
    for f, ts in enumerate(u.trajectory):
        np.testing.assert_array_equal(ts.positions[:, :2], r.position[f].astype(np.float32))
