"""freud 3.4 and granmd on the same frames of the run: two observables both compute.

- Clusters: freud.cluster.Cluster with neighbours closer than granmd's cut against granmd's
  friends-of-friends clusters (frame files analysis/frame_<step>.h5, table clusters: size, count,
  cut), at the run's in-situ cut R2 = 1.1 (analysis.cluster_cut; this short run has only pairs
  then) and at 1.6 (`granmd analyze --from-trajectory --set analysis.cluster_cut=1.6`: clusters
  of many sizes).
- The pair correlation g(r): freud.density.RDF's cumulative count n_r at r = R2 is the mean
  number of neighbours within R2, rho int_0^R2 g(r) 2 pi r dr, so N n_r(R2) / 2 is the number of
  pairs closer than R2: granmd's thermo.csv `contacts` at the frame's step (pairs within the
  shell potential's range, counted by the force loop).

Tolerance: both are counts and must agree exactly, but freud works in float32 (coordinates
rounded to 2^-24 L, 6e-6 R1 here), so a pair whose distance lies within that of the cut may fall
on the other side for freud than for granmd's float64 (this run has such pairs: at t = 0 one of
3000 disks' pairs lies within 2.4e-5 of R2). So each comparison is made twice: freud's own
answer must be within the number of those ambiguous pairs (counted in float64; each changes the
contacts or the number of clusters by at most one), and freud's answer on its own neighbour
list with the pairs' distances taken in float64 must be exact. A negative control with the cut
1% smaller shows the comparison tells cuts apart.
"""
from __future__ import annotations

import csv

import h5py
import numpy as np
import pytest
from conftest import granmd

R2 = 1.1  # potential.r2's default, the cut of both observables in this run


POSTHOC_CUT = 1.6


@pytest.fixture(scope="module")
def frames_by_cut(run_dir):
    """cut -> the folder of granmd's frame files analysed with it."""
    granmd("analyze", "--from-trajectory", run_dir, "--set", f"analysis.cluster_cut={POSTHOC_CUT}")
    return {R2: run_dir / "analysis", POSTHOC_CUT: run_dir / "analysis_posthoc" / "analysis"}


def frame_clusters(frames, step):
    with h5py.File(frames / f"frame_{step:012d}.h5", "r") as f:
        g = f["clusters"]
        cut = float(g["cut"][()])
        return cut, dict(zip(g["size"][()].astype(int), g["count"][()].astype(int)))


def contacts_at(run_dir, step):
    with open(run_dir / "thermo.csv") as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            if int(row["step"]) == step:
                return int(float(row["contacts"]))
    raise AssertionError(f"no thermo.csv row at step {step}")


def system(reference, f):
    import freud

    box = freud.box.Box.square(reference.L)
    points = np.c_[reference.position[f] - reference.L / 2, np.zeros(len(reference.position[f]))]
    return box, box.wrap(points.astype(np.float32))


DELTA_FACTOR = 4 * 2.0 ** -24  # times L: a safe bound on freud's float32 error of a distance


def float64_neighbors(reference, f, cut):
    """freud's neighbour list (AABBQuery, a little beyond the cut) keeping the pairs whose float64
    distance is below the cut, and the number of pairs within DELTA of the cut (the ambiguous ones)."""
    import freud

    delta = DELTA_FACTOR * reference.L
    box, points = system(reference, f)
    nlist = freud.locality.AABBQuery(box, points).query(points, {"r_max": cut + 2 * delta, "exclude_ii": True}).toNeighborList()
    x = reference.position[f]
    d = x[nlist.query_point_indices] - x[nlist.point_indices]
    d -= reference.L * np.round(d / reference.L)
    r = np.hypot(d[:, 0], d[:, 1])
    ambiguous = int(np.sum(np.abs(r - cut) <= delta)) // 2  # each pair is listed both ways
    return nlist.copy().filter(r < cut), ambiguous


def pair_count(nlist):
    return int(np.sum(nlist.query_point_indices < nlist.point_indices))


def freud_clusters(reference, f, cut, neighbors=None):
    import freud

    c = freud.cluster.Cluster()
    c.compute(system(reference, f), neighbors=neighbors if neighbors is not None else {"r_max": cut})
    sizes = np.bincount(c.cluster_idx)
    counts = np.bincount(sizes)
    return {s: int(n) for s, n in enumerate(counts) if n > 0}


@pytest.mark.parametrize("wanted", [R2, POSTHOC_CUT])
def test_cluster_sizes_agree_with_freud(frames_by_cut, reference, wanted):
    for f, step in enumerate(reference.step):
        cut, granmd_sizes = frame_clusters(frames_by_cut[wanted], int(step))
        assert cut == wanted
        assert sum(s * n for s, n in granmd_sizes.items()) == reference.position.shape[1]
        exact, ambiguous = float64_neighbors(reference, f, cut)
        assert freud_clusters(reference, f, cut, neighbors=exact) == granmd_sizes, f"frame {f} (step {step})"
        own = freud_clusters(reference, f, cut)
        assert abs(sum(own.values()) - sum(granmd_sizes.values())) <= ambiguous, (f, ambiguous)
        if ambiguous == 0:
            assert own == granmd_sizes, f"frame {f} (step {step})"
    # clusters by the end, so the comparison is not of singletons only (at 1.6: many sizes)
    assert max(granmd_sizes) >= (2 if wanted == R2 else 10), granmd_sizes
    # negative control: a cut 1% smaller is another answer
    assert freud_clusters(reference, len(reference.step) - 1, 0.99 * wanted) != granmd_sizes


def test_pair_correlation_integral_agrees_with_the_contact_count(run_dir, reference):
    import freud

    n = reference.position.shape[1]
    checked = 0
    for f, step in enumerate(reference.step):
        contacts = contacts_at(run_dir, int(step))
        rdf = freud.density.RDF(bins=110, r_max=R2)
        rdf.compute(system(reference, f))
        assert abs(rdf.bin_edges[-1] - R2) < 1e-6
        pairs = rdf.n_r[-1] * n / 2
        assert abs(pairs - round(pairs)) < 1e-3 * max(1.0, pairs)
        exact, ambiguous = float64_neighbors(reference, f, R2)
        assert pair_count(exact) == contacts, f"frame {f} (step {step})"
        assert abs(round(pairs) - contacts) <= ambiguous, (f, round(pairs), contacts, ambiguous)
        checked += contacts > 0
    assert checked >= 2  # contacts exist in most frames: the comparison is not 0 == 0
