// The H5MD writer's additions for other tools: the units module (`unit` attributes), the fixed
// particles/all/id and particles/all/species elements, and the author; read with h5py.
#include <gtest/gtest.h>

#include <string>

#include "granmd/core/units.hpp"
#include "granmd/io/h5md.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

class H5mdUnits : public IoTest {};

TEST_F(H5mdUnits, UnitsIdsSpeciesAndAuthorAreWritten) {
  const auto path = file("t.h5");
  TrajectoryMetadata meta;
  meta.author = "A. N. Author";
  meta.diameter = 1.25;
  H5mdTrajectoryWriter w;
  w.open(path, 50, 12.0, meta);
  ParticleState s = shuffled_state(50, 12.0, 4);
  w.append(s);
  w.close();
  const char* script = R"PY(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    a = f["particles/all"]
    unit = lambda d: d.attrs["unit"].decode()
    assert unit(a["position/value"]) == "R1"
    assert unit(a["box/edges"]) == "R1"
    assert unit(a["velocity/value"]) == "R1/tau"
    assert unit(a["position/time"]) == "tau" and unit(a["velocity/time"]) == "tau"  # shared
    assert unit(f["observables/dissipated_energy/value"]) == "eps"
    assert "unit" not in a["position/step"].attrs  # steps are counts
    assert list(f["h5md/modules/units"].attrs["version"]) == [1, 0]
    assert f["h5md/modules/units"].attrs["system"].decode() == sys.argv[2]
    assert (a["id"][:] == np.arange(50)).all() and a["id"].dtype == np.int64
    assert (a["species"][:] == 0).all() and a["species"].shape == (50,)
    assert (a["diameter"][:] == 1.25).all() and a["diameter"].attrs["unit"].decode() == "R1"
    assert f["h5md/author"].attrs["name"].decode() == "A. N. Author"
print("ok")
)PY";
  EXPECT_PYTHON_OK(run_python(dir_, script, {path.string(), units::kStatement}));
  // The reader still reads the frame.
  EXPECT_EQ(read_h5md_frame(path).size(), 50u);
}

// A 3D state (the engine's BasicSimulation<3>) is written in H5MD's 3D layout: a cube box of
// dimension 3, [frames, N, 3] positions, velocities and image counts, in id order (read back
// with h5py, independently of granmd's reader).
TEST_F(H5mdUnits, AThreeDimensionalStateIsWrittenInTheThreeDimensionalLayout) {
  const fs::path path = file("three.h5");
  ParticleState s;
  s.dimension = 3;
  s.box = Box(9.0);
  s.resize(4);
  s.id = {2, 0, 3, 1};
  for (std::size_t i = 0; i < 4; ++i) {
    const double k = static_cast<double>(s.id[i]);
    s.x[i] = 1 + k;
    s.y[i] = 2 + k;
    s.z[i] = 3 + k;
    s.vx[i] = -k;
    s.vy[i] = 0.5 * k;
    s.vz[i] = 0.25 + k;
    s.image_x[i] = static_cast<std::int32_t>(k);
    s.image_y[i] = 0;
    s.image_z[i] = -static_cast<std::int32_t>(k);
  }
  TrajectoryMetadata meta;
  meta.dimension = 3;
  H5mdTrajectoryWriter w;
  w.open(path, 4, 9.0, meta);
  w.append(s);
  ParticleState flat = shuffled_state(4, 9.0, 1);  // a 2D state does not fit a 3D trajectory
  EXPECT_THROW(w.append(flat), std::invalid_argument);
  w.close();
  const char* script = R"PY(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    a = f["particles/all"]
    assert a["box"].attrs["dimension"] == 3
    assert [b.decode() for b in a["box"].attrs["boundary"]] == ["periodic"] * 3
    assert (a["box/edges"][:] == [9, 9, 9]).all()
    k = np.arange(4.0)
    assert a["position/value"].shape == (1, 4, 3)
    assert (a["position/value"][0] == np.stack([1 + k, 2 + k, 3 + k], 1)).all()
    assert (a["velocity/value"][0] == np.stack([-k, 0.5 * k, 0.25 + k], 1)).all()
    assert (a["image/value"][0] == np.stack([k, 0 * k, -k], 1)).all()
print("ok")
)PY";
  EXPECT_PYTHON_OK(run_python(dir_, script, {path.string()}));
}

TEST_F(H5mdUnits, AuthorDefaultsToUnknown) {
  const auto path = file("plain.h5");
  H5mdTrajectoryWriter w;
  w.open(path, 10, 8.0, TrajectoryMetadata{});
  w.append(shuffled_state(10, 8.0, 1));
  w.close();
  const char* script = R"PY(
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f["h5md/author"].attrs["name"].decode() == "unknown"
print("ok")
)PY";
  EXPECT_PYTHON_OK(run_python(dir_, script, {path.string()}));
}

}  // namespace
}  // namespace granmd::test
