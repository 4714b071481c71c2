#pragma once
// Structure-aware fuzzing of granmd's HDF5 readers (H5MD trajectories, checkpoints).
//
// Why not raw bytes: mutating an HDF5 file's bytes mostly tests the HDF5 library's own parser,
// and Debian 12's HDF5 1.10.8 is not robust to that. Within 40 mutated inputs the raw-byte
// targets (fuzz_h5md, fuzz_checkpoint; kept for runs by hand) reach a heap-buffer-overflow inside
// HDF5 (strcmp in H5B_find under H5G__stab_lookup, from H5Lexists on a corrupted symbol table),
// which no code of ours can prevent. What granmd's readers must survive is a *well-formed* HDF5
// file whose content is hostile: missing or extra objects, a dataset of the wrong rank, shape or
// type, a declared shape of 2^31 x 3 in a file of kilobytes (chunked, never written), NaN, inf
// and huge values, missing or wrong attributes, a group where a dataset belongs. This mutator
// makes such files: it copies a valid base file (a real granmd output, fuzz/hdf5-bases/) and
// applies edits, read from the fuzz input, through the HDF5 API. The file stays well-formed,
// so every finding is granmd's.
//
// Input layout: byte 0 picks the base file; then edits of 4 bytes each (op, object, p1, p2),
// some reading extra bytes for shapes. An empty input is the base file itself, which must read.
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace granmd::fuzz {

class ByteStream {
 public:
  explicit ByteStream(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  bool has(std::size_t n) const { return pos_ + n <= bytes_.size(); }
  std::uint8_t next() { return has(1) ? bytes_[pos_++] : 0; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

// Every object of the file (groups and datasets), in HDF5's name order, so that an object index
// of the input names the same object on every run.
inline std::vector<std::pair<std::string, H5O_type_t>> list_objects(hid_t file) {
  std::vector<std::pair<std::string, H5O_type_t>> out;
  auto visit = [](hid_t, const char* name, const H5O_info_t* info, void* op_data) -> herr_t {
    auto& list = *static_cast<std::vector<std::pair<std::string, H5O_type_t>>*>(op_data);
    if (std::string(name) != ".") list.emplace_back(std::string("/") + name, info->type);
    return 0;
  };
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, visit, &out, H5O_INFO_BASIC);  // HDF5 1.10 API
  return out;
}

// Declared extents a hostile file may claim: empty, small, off by one around the bases' N (24,
// 30 particles, 2-3 frames), and far beyond what its few kilobytes could hold.
inline constexpr std::array<hsize_t, 12> kExtents = {
    0, 1, 2, 3, 23, 24, 25, 30, 1000, 50'000'000, hsize_t{1} << 31, 1'000'000'000'000};

// Values a hostile dataset may hold, written through a double memory type (HDF5 converts, with
// clipping, to the dataset's type).
inline constexpr std::array<double, 11> kValues = {std::numeric_limits<double>::quiet_NaN(),
                                                   std::numeric_limits<double>::infinity(),
                                                   -std::numeric_limits<double>::infinity(),
                                                   1e300,
                                                   -1e300,
                                                   -1.0,
                                                   0.0,
                                                   9.3e18,
                                                   1e-320,
                                                   0.5,
                                                   2147483648.0};

inline hid_t pick_type(std::uint8_t k) {
  switch (k % 7) {
    case 0: return H5Tcopy(H5T_NATIVE_INT32);
    case 1: return H5Tcopy(H5T_NATIVE_INT64);
    case 2: return H5Tcopy(H5T_NATIVE_UINT8);
    case 3: return H5Tcopy(H5T_NATIVE_FLOAT);
    case 4: return H5Tcopy(H5T_NATIVE_DOUBLE);
    case 5: {
      hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, H5T_VARIABLE);
      return t;
    }
    default: {
      hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, 8);
      return t;
    }
  }
}

// Replaces the object at `path` by a chunked dataset of `type` and the given extents, never
// written: its declared size costs the file nothing (chunks are allocated on write).
inline void make_dataset(hid_t file, const std::string& path, hid_t type,
                         const std::vector<hsize_t>& dims) {
  H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  std::vector<hsize_t> maxdims(dims.size(), H5S_UNLIMITED), chunk(dims.size());
  for (std::size_t i = 0; i < dims.size(); ++i) chunk[i] = std::clamp<hsize_t>(dims[i], 1, 16);
  hid_t space = dims.empty()
                    ? H5Screate(H5S_SCALAR)
                    : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data());
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (!dims.empty()) H5Pset_chunk(dcpl, static_cast<int>(dims.size()), chunk.data());
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t d = H5Dcreate2(file, path.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
  if (d >= 0) H5Dclose(d);
  H5Pclose(lcpl);
  H5Pclose(dcpl);
  H5Sclose(space);
}

// Writes kValues[value] into element `element` (mod its size) of a numeric dataset.
inline void write_value(hid_t file, const std::string& path, std::uint8_t element,
                        std::uint8_t value) {
  hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (d < 0) return;
  hid_t type = H5Dget_type(d);
  hid_t space = H5Dget_space(d);
  const H5T_class_t cls = H5Tget_class(type);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if ((cls == H5T_INTEGER || cls == H5T_FLOAT) && n > 0 && n <= 1'000'000) {
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    // the element's coordinates from its flat index
    hsize_t flat = static_cast<hsize_t>(element) % static_cast<hsize_t>(n);
    std::vector<hsize_t> coord(dims.size());
    for (std::size_t i = dims.size(); i-- > 0;) {
      coord[i] = flat % dims[i];
      flat /= dims[i];
    }
    if (rank > 0) H5Sselect_elements(space, H5S_SELECT_SET, 1, coord.data());
    hid_t mem = H5Screate(H5S_SCALAR);
    const double v = kValues[value % kValues.size()];
    // HDF5's conversion of NaN or out-of-range values to an integer type clips them (or reports
    // an exception it then ignores): the integer dataset gets its extreme values.
    H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &v);
    H5Sclose(mem);
  }
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(d);
}

inline void edit_attribute(hid_t file, const std::string& path, std::uint8_t which,
                           std::uint8_t how) {
  hid_t obj = H5Oopen(file, path.c_str(), H5P_DEFAULT);
  if (obj < 0) return;
  H5O_info_t info;
  if (H5Oget_info2(obj, &info, H5O_INFO_NUM_ATTRS) >= 0 && info.num_attrs > 0) {
    const hsize_t k = which % info.num_attrs;
    char name[256] = {};
    H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
    H5Adelete(obj, name);
    if (how % 3 != 0) {  // rewritten with another type and a hostile value, or only deleted
      hid_t space = H5Screate(H5S_SCALAR);
      hid_t type = pick_type(how);
      hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0) {
        if (H5Tget_class(type) == H5T_STRING) {
          const char* text = "\xff\xfe not a unit";
          if (H5Tis_variable_str(type) > 0) {
            H5Awrite(a, type, &text);
          } else {
            H5Awrite(a, type, text);
          }
        } else {
          const double v = kValues[how % kValues.size()];
          H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
        }
        H5Aclose(a);
      }
      H5Tclose(type);
      H5Sclose(space);
    }
  }
  H5Oclose(obj);
}

// Applies the input's edits to `file` (opened read-write).
inline void apply_edits(hid_t file, ByteStream& in) {
  int edits = 0;
  while (in.has(4) && edits++ < 16) {
    const auto objects = list_objects(file);
    if (objects.empty()) return;
    const std::uint8_t op = in.next();
    const auto& [path, type] = objects[in.next() % objects.size()];
    const std::uint8_t p1 = in.next(), p2 = in.next();
    switch (op % 6) {
      case 0:  // the object is missing
        H5Ldelete(file, path.c_str(), H5P_DEFAULT);
        break;
      case 1: {  // a dataset of another rank and shape (rank 0..3), declared only
        const std::size_t rank = p1 % 4;
        std::vector<hsize_t> dims(rank);
        if (rank > 0) dims[0] = kExtents[p2 % kExtents.size()];
        for (std::size_t i = 1; i < rank; ++i) dims[i] = kExtents[in.next() % kExtents.size()];
        hid_t t = pick_type(in.next());
        make_dataset(file, path, t, dims);
        H5Tclose(t);
        break;
      }
      case 2:  // one hostile value
        if (type == H5O_TYPE_DATASET) write_value(file, path, p1, p2);
        break;
      case 3:  // an attribute missing or of the wrong type and value
        edit_attribute(file, path, p1, p2);
        break;
      case 4:  // a group where a dataset was, or a scalar dataset where a group was
        H5Ldelete(file, path.c_str(), H5P_DEFAULT);
        if (type == H5O_TYPE_DATASET) {
          hid_t g = H5Gcreate2(file, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
          if (g >= 0) H5Gclose(g);
        } else {
          hid_t t = pick_type(p1);
          make_dataset(file, path, t, {});
          H5Tclose(t);
        }
        break;
      default: {  // a dataset of the same type with one extent changed (frames, particles, axes)
        hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
        if (d < 0) break;
        hid_t t = H5Dget_type(d), space = H5Dget_space(d);
        const int rank = H5Sget_simple_extent_ndims(space);
        std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
        H5Sget_simple_extent_dims(space, dims.data(), nullptr);
        H5Sclose(space);
        H5Dclose(d);
        if (!dims.empty()) dims[p1 % dims.size()] = kExtents[p2 % kExtents.size()];
        make_dataset(file, path, t, dims);
        H5Tclose(t);
        break;
      }
    }
  }
}

// Writes the mutated file: the base picked by the input's first byte, written to `out` from
// its bytes in memory (not fs::copy_file, whose copy_file_range libFuzzer's timer signal can
// interrupt: EINTR), then edited.
inline void write_mutated(std::span<const std::uint8_t> input,
                          const std::vector<std::string>& bases, const std::filesystem::path& out) {
  ByteStream in(input);
  const std::string& base = bases[in.next() % bases.size()];
  {
    std::ofstream file(out, std::ios::binary | std::ios::trunc);
    file.write(base.data(), static_cast<std::streamsize>(base.size()));
    if (!file) std::abort();  // the fuzzer's own disk: no input can be judged
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) std::abort();  // a base file that HDF5 cannot open: the corpus is broken
  apply_edits(file, in);
  H5Fclose(file);
}

// The bytes of a target's base files, fuzz/hdf5-bases/<kind>/*.h5 in the source tree, in name
// order.
inline std::vector<std::string> base_files(const char* kind) {
  std::vector<std::filesystem::path> paths;
  for (const auto& e : std::filesystem::directory_iterator(
           std::filesystem::path(GRANMD_SOURCE_DIR) / "fuzz" / "hdf5-bases" / kind))
    if (e.path().extension() == ".h5") paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) std::abort();
  std::vector<std::string> out;
  for (const auto& p : paths) {
    std::ifstream file(p, std::ios::binary);
    out.emplace_back(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  return out;
}

}  // namespace granmd::fuzz
