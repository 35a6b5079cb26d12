add_library(sandfish_lib
  sandfish/scene/value.cpp
  sandfish/scene/schema.cpp
  sandfish/scene/scene.cpp
  sandfish/dem/grains.cpp
  sandfish/dem/engine.cpp
  sandfish/dem/neighbours.cpp
  sandfish/dem/active_region.cpp
  sandfish/dem/integrator.cpp
  sandfish/dem/pair_kernel.cpp
  sandfish/dem/walls.cpp
  sandfish/dem/bed.cpp
  sandfish/io/h5.cpp
  sandfish/io/h5md.cpp
  sandfish/io/grainfile.cpp
  sandfish/io/interchange.cpp
  sandfish/io/atomic.cpp
  sandfish/io/xdmf.cpp
  sandfish/io/vtk.cpp
  sandfish/run/console.cpp
  sandfish/run/setup.cpp
  sandfish/run/guards.cpp
  sandfish/run/loop.cpp
  sandfish/run/results.cpp
  sandfish/run/runner.cpp
  sandfish/run/grain_run.cpp
  sandfish/run/bed_kind.cpp
  sandfish/run/vacuum.cpp
  sandfish/run/visual.cpp
  sandfish/run/rft_run.cpp
  sandfish/run/recorded.cpp
  sandfish/run/swim_kind.cpp
  sandfish/run/drag_kind.cpp
  sandfish/run/placement.cpp
  sandfish/body/mesh.cpp
  sandfish/body/segments.cpp
  sandfish/swimmer/gait.cpp
  sandfish/swimmer/multibody.cpp
  sandfish/rft/rft.cpp
  sandfish/contact/prism.cpp
  sandfish/contact/body_layer.cpp
  sandfish/rft/rft_swimming.cpp
  sandfish/study/study.cpp
  sandfish/study/stats.cpp
  sandfish/study/executor.cpp
  sandfish/study/aggregate.cpp
)
target_include_directories(sandfish_lib PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_compile_definitions(sandfish_lib PRIVATE SANDFISH_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets")
target_link_libraries(sandfish_lib PUBLIC
  PkgConfig::YAMLCPP PkgConfig::BULLET Eigen3::Eigen assimp::assimp ${HDF5_C_LIBRARIES}
  fmt::fmt nlohmann_json::nlohmann_json)
if(SANDFISH_OPENMP)
  target_link_libraries(sandfish_lib PUBLIC OpenMP::OpenMP_CXX)
else()
  # Serial build: the kernels' `omp simd` loops still vectorise; the thread pragmas are ignored.
  target_compile_options(sandfish_lib PRIVATE -fopenmp-simd -Wno-unknown-pragmas)
endif()
# sqrt without errno lets the contact kernels vectorise; results are unchanged.
# -fno-trapping-math (no program here enables floating-point traps) lets GCC
# if-convert the friction law's division under a condition: without it, and
# without AVX-512's masked division, the pair loop stays scalar (AVX2 hosts:
# docs/benchmark.md, 'Another host'). Results are unchanged.
target_compile_options(sandfish_lib PRIVATE -Wall -Wextra -fno-math-errno -fno-trapping-math)
if(SANDFISH_NATIVE)
  target_compile_options(sandfish_lib PUBLIC -march=native)
endif()

add_dependencies(sandfish_lib sandfish_version)

add_executable(sandfish main.cpp)
target_link_libraries(sandfish PRIVATE sandfish_lib CLI11::CLI11)
target_compile_definitions(sandfish PRIVATE SANDFISH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(sandfish sandfish_version)
set_target_properties(sandfish PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
