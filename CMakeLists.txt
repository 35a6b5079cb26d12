cmake_minimum_required(VERSION 3.25)
project(sandfish VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SANDFISH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SANDFISH_NATIVE "Compile for this machine's CPU (-march=native): the contact kernel vectorises; turn off for portable binaries" ON)
option(SANDFISH_OPENMP "Thread-parallel kernels with OpenMP" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(SANDFISH_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# Version header, regenerated at every build from `git describe`.
set(SANDFISH_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/sandfish/version.hpp)
add_custom_target(sandfish_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${SANDFISH_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
          -DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}
          -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${SANDFISH_VERSION_HEADER}
  COMMENT "Version header")

add_subdirectory(src)
if(SANDFISH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
