#pragma once
// The memory this process may use, for the checks that refuse a job before allocating it (the
// run's preflight, run/memory_estimate.hpp; the readers' bound on a dataset, io/hdf5_reader.cpp).
#include <cstdint>

namespace granmd {

// Bytes: the smaller of /proc/meminfo's MemAvailable and the cgroup limit less its use (v2
// /sys/fs/cgroup/memory.max, v1 memory/memory.limit_in_bytes; "max" or absent is no limit). The
// environment variable GRANMD_MEMORY_LIMIT_BYTES, when set, replaces it (a number of bytes, such
// as 8e9 or 8000000000; anything else is an InputError). UINT64_MAX when nothing can be read.
std::uint64_t available_memory_bytes();

}  // namespace granmd
