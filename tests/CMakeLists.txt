find_package(GTest REQUIRED)
include(GoogleTest)

set(SANDFISH_TEST_SOURCES
  scene/test_scene.cpp
  io/test_h5md.cpp
  io/test_interchange.cpp
  contact/test_hertz.cpp
  contact/test_laws.cpp
  dem/test_engine.cpp
  dem/test_bed.cpp
  body/test_mesh.cpp
  swimmer/test_gait.cpp
  swimmer/test_multibody.cpp
  run/test_vacuum.cpp
  rft/test_rft.cpp
  run/test_guards.cpp
  contact/test_prism.cpp
  contact/test_body_layer.cpp
  run/test_swim.cpp
  run/test_drag.cpp
  run/test_resume.cpp
  run/test_snapshot_fields.cpp
  run/test_provenance.cpp
  study/test_stats.cpp
  study/test_plan.cpp
)
add_executable(sandfish_tests ${SANDFISH_TEST_SOURCES})
target_link_libraries(sandfish_tests PRIVATE sandfish_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(sandfish_tests PRIVATE
  SANDFISH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SANDFISH_TEST_OUT="${CMAKE_BINARY_DIR}/test-out")
gtest_discover_tests(sandfish_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")

# Command-line behaviour: exit codes, the default scene, and h5py reading the output.
add_test(NAME cli.exit_codes
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_cli.py $<TARGET_FILE:sandfish>
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-out/cli)

# Hostile inputs (tests/hostile/): malformed scenes, meshes and bed files, a
# full disk, inputs that are not files, and a bounded fuzz run of the readers.
add_test(NAME cli.hostile_inputs
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/hostile/run_hostile.py $<TARGET_FILE:sandfish>
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-out/hostile --fuzz-seconds 25)
set_tests_properties(cli.hostile_inputs PROPERTIES TIMEOUT 900)

# ParaView (Debian's pvpython under an Xvfb the test starts) reads a swim and
# a drag run through run.xmf with both XDMF readers and renders them.
find_program(PVPYTHON pvpython)
find_program(XVFB Xvfb)
if(PVPYTHON AND XVFB)
  add_test(NAME cli.paraview
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_paraview.py $<TARGET_FILE:sandfish>
            ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-out/paraview)
  set_tests_properties(cli.paraview PROPERTIES TIMEOUT 900)
else()
  message(WARNING "pvpython or Xvfb not found: the ParaView test is not built "
                  "(scripts/install-deps.sh installs paraview, python3-paraview and xvfb)")
endif()

# Every HDF5 file of a bed, swim and drag run against the H5MD 1.1 rules.
add_test(NAME cli.h5md_conformance
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/io/test_h5md_conformance.py
          $<TARGET_FILE:sandfish> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-out/h5md)

# `sandfish study` on a tiny study: locally (resume, change refusal, the
# numbers recomputed in Python) and through a real single-node Slurm that
# the test starts (scripts/slurm-local.sh).
add_test(NAME cli.study
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_study.py $<TARGET_FILE:sandfish>
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-out/study-cli)
set_tests_properties(cli.study PROPERTIES TIMEOUT 900)

# scripts/paper_report.py (docs/paper.md) on a study folder of known numbers:
# Table 2 refitted per bed, power / f, paired ratios, Welch intervals.
add_test(NAME cli.paper_report
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_paper_report.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-out/paper-report)

# The benchmark scripts' round-by-round speed-up and its 95 % interval
# (scripts/sandfish_tools.paired_ratio): exact binomial coverage, known
# ratios, and coverage by simulation.
add_test(NAME cli.bench_stats
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_bench_stats.py ${CMAKE_SOURCE_DIR})

# pour.target_volume_fraction: two seeds x two targets reached and held, and
# the targets the law cannot hold refused (tests/bed/target.yaml).
add_test(NAME cli.bed_target
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/bed/test_target.py $<TARGET_FILE:sandfish>
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-out/bed-target)
set_tests_properties(cli.bed_target PROPERTIES TIMEOUT 900)

# A bed through a real LAMMPS and back (data file out, dump in), where LAMMPS
# is installed (SANDFISH_WITH_LAMMPS=1 bash scripts/install-deps.sh).
find_program(LMP lmp)
if(LMP)
  add_test(NAME cli.lammps_roundtrip
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/io/test_lammps_roundtrip.py
            $<TARGET_FILE:sandfish> ${LMP} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-out/lammps)
endif()
