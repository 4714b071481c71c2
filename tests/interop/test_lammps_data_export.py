"""`granmd export RUN --format lammps-data --frame K` (a state to continue in LAMMPS) opened by
OVITO and MDAnalysis 2.11: box, LAMMPS ids (granmd's + 1), positions and velocities of frame K.
The file holds every float64 exactly (shortest round-trip digits). OVITO keeps float64 but its
own text parser may land one ulp off (about 10% of the coordinates here): within one ulp.
MDAnalysis stores float32 and must match the float32 rounding exactly; it needs the atom style
named (it assumes `full`) and, since it takes a data file to be in LAMMPS's real units and
converts velocities from A/fs to A/ps (x 1000), convert_units=False for lj units."""
from __future__ import annotations

import numpy as np

FRAME = 2  # conftest's export --frame 2


def assert_within_one_ulp(actual, expected):
    gap = np.abs(np.asarray(actual) - expected)
    assert np.all(gap <= np.spacing(np.abs(expected))), gap.max()


def test_ovito_reads_box_ids_positions_velocities(exports, reference):
    from ovito.io import import_file

    r = reference
    n = r.position.shape[1]
    data = import_file(str(exports["lammps-data"]), atom_style="atomic").compute()
    np.testing.assert_array_equal(np.diag(data.cell[:, :3]), [r.L, r.L, 1.0])
    np.testing.assert_array_equal(data.cell[:, 3], [0.0, 0.0, -0.5])
    ids = np.asarray(data.particles.identifiers)
    np.testing.assert_array_equal(ids, np.arange(1, n + 1))
    assert_within_one_ulp(np.asarray(data.particles.positions)[:, :2], r.position[FRAME])
    assert_within_one_ulp(np.asarray(data.particles.velocities)[:, :2], r.velocity[FRAME])
    assert np.all(np.asarray(data.particles.positions)[:, 2] == 0)
    np.testing.assert_array_equal(np.asarray(data.particles["Periodic Image"])[:, :2], r.image[FRAME])


def test_mdanalysis_reads_box_ids_positions_velocities(exports, reference):
    import MDAnalysis as mda

    r = reference
    n = r.position.shape[1]
    u = mda.Universe(str(exports["lammps-data"]), format="DATA", atom_style="id type x y z", convert_units=False)
    assert len(u.atoms) == n
    np.testing.assert_array_equal(u.atoms.ids, np.arange(1, n + 1))
    np.testing.assert_array_equal(u.dimensions, np.float32([r.L, r.L, 1.0, 90, 90, 90]))
    np.testing.assert_array_equal(u.atoms.positions[:, :2], r.position[FRAME].astype(np.float32))
    np.testing.assert_array_equal(u.atoms.velocities[:, :2], r.velocity[FRAME].astype(np.float32))
    np.testing.assert_array_equal(u.atoms.masses, 1.0)


def test_mdanalysis_converts_velocities_unless_told_not_to(exports, reference):
    """Why docs/file-formats.md says convert_units=False: by default the velocities come x 1000."""
    import MDAnalysis as mda

    u = mda.Universe(str(exports["lammps-data"]), format="DATA", atom_style="id type x y z")
    np.testing.assert_allclose(u.atoms.velocities[:, :2], 1000 * reference.velocity[FRAME], rtol=1e-6, atol=1e-6)
