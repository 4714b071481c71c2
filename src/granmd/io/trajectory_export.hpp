#pragma once
// `granmd export`: frames of a run's trajectory.h5 (or any H5MD file read_h5md_frame accepts) in
// the formats other programs open (docs/file-formats.md, "granmd export"): any format of the
// registry (trajectory_formats.hpp) with a writer; cli/ only parses the options.
#include <string>

namespace granmd {

struct ExportRequest {
  std::string input;            // run directory or H5MD file
  std::string format;           // a format with a writer: gsd, xyz, h5md, lammps-data
  std::string out;              // output file; empty: the default of the format
  std::string frames;           // "all", or indices "0,5,-1"; empty: all (lammps-data: the last)
  std::string h5md_box = "2d";  // h5md: "2d" (granmd's layout) or "3d" (a flat system in a 3D box)
};

// Bad input (unknown format, missing run, frame out of range, ...) -> InputError before anything
// is written; the output appears whole or not at all.
void export_trajectory(const ExportRequest& request);

}  // namespace granmd
