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
  H5mdMetadata meta;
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

TEST_F(H5mdUnits, AuthorDefaultsToUnknown) {
  const auto path = file("plain.h5");
  H5mdTrajectoryWriter w;
  w.open(path, 10, 8.0, H5mdMetadata{});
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
