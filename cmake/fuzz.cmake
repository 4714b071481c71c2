# The libFuzzer targets of fuzz/ (GRANMD_FUZZ=ON, clang; cmake/sanitize.cmake sets the flags).
# One executable per reader; scripts/sanitize_and_fuzz.sh runs each for a bounded number of
# inputs from its committed corpus, fuzz/corpus/<target>/.
if(GRANMD_FUZZ)
  function(granmd_fuzz_target name source)
    add_executable(${name} ${CMAKE_SOURCE_DIR}/fuzz/${source})
    target_link_libraries(${name} PRIVATE granmd_io granmd_config)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${name} PRIVATE ${ARGN})
  endfunction()
  # format enumerator, and the suffix of the file the bytes are written to
  granmd_fuzz_target(fuzz_gsd fuzz_trajectory.cpp
    GRANMD_FUZZ_FORMAT=granmd::TrajectoryFormat::gsd GRANMD_FUZZ_SUFFIX=".gsd")
  granmd_fuzz_target(fuzz_h5md fuzz_trajectory.cpp
    GRANMD_FUZZ_FORMAT=granmd::TrajectoryFormat::h5md GRANMD_FUZZ_SUFFIX=".h5")
  granmd_fuzz_target(fuzz_lammps_data fuzz_trajectory.cpp
    GRANMD_FUZZ_FORMAT=granmd::TrajectoryFormat::lammps_data GRANMD_FUZZ_SUFFIX=".data")
  granmd_fuzz_target(fuzz_lammps_dump fuzz_trajectory.cpp
    GRANMD_FUZZ_FORMAT=granmd::TrajectoryFormat::lammps_dump GRANMD_FUZZ_SUFFIX=".dump")
  granmd_fuzz_target(fuzz_detect fuzz_trajectory.cpp
    GRANMD_FUZZ_FORMAT=granmd::TrajectoryFormat::automatic GRANMD_FUZZ_SUFFIX=".in")
  # Raw bytes of HDF5 files mostly test the HDF5 library's parser (fuzz/hdf5_mutator.hpp): these
  # two are for runs by hand (corpus: fuzz/hdf5-bases/<kind>/); CI runs the content targets.
  granmd_fuzz_target(fuzz_h5md_content fuzz_hdf5.cpp GRANMD_FUZZ_KIND="h5md"
    GRANMD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  granmd_fuzz_target(fuzz_checkpoint_content fuzz_hdf5.cpp GRANMD_FUZZ_KIND="checkpoint"
    GRANMD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  granmd_fuzz_target(fuzz_config fuzz_config.cpp)
  granmd_fuzz_target(fuzz_checkpoint fuzz_checkpoint.cpp)
  add_custom_target(fuzz_targets DEPENDS fuzz_gsd fuzz_h5md fuzz_lammps_data fuzz_lammps_dump
    fuzz_detect fuzz_config fuzz_checkpoint fuzz_h5md_content fuzz_checkpoint_content)
endif()
