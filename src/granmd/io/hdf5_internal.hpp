#pragma once
// Internal to the io module's HDF5 layer (hdf5_handle.cpp writes, hdf5_reader.cpp reads): the
// helpers both halves share. Not for use outside src/granmd/io/.
#include <algorithm>
#include <span>
#include <string>

#include "granmd/io/hdf5_handle.hpp"

namespace granmd::h5::internal {

// " (HDF5: <innermost message>)", or "" when HDF5 recorded nothing useful.
inline std::string detail() {
  const std::string message = last_error();
  return message.empty() ? std::string() : " (HDF5: " + message + ")";
}

// Closes every handle, in order, even after a failure; false if one failed, with `why` the
// detail() of the first failure.
template <class... Handles>
bool close_all(std::string& why, Handles&... handles) {
  bool ok = true;
  auto one = [&](Handle& handle) {
    if (handle.close() < 0 && ok) {
      ok = false;
      why = detail();
    }
  };
  (one(handles), ...);
  return ok;
}

inline hsize_t product(std::span<const hsize_t> dims) {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

inline Dims extent(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  Dims dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

inline const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER: return "integer";
    case H5T_FLOAT: return "floating-point";
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    default: return "non-numeric";
  }
}

// The file-access property list every file is opened with (file locking where it is supported).
hid_t file_access();

}  // namespace granmd::h5::internal
