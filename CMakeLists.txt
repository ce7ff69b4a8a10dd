cmake_minimum_required(VERSION 3.25)
project(polyhex VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake" "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB")

option(POLYHEX_BUILD_TESTS "Build the tests" ON)
set(POLYHEX_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared folder with meshes/, peers/ and checks/ (tests and benchmarks read it)")

# --- dependencies (Debian 12 packages; see scripts/install-deps.sh) ---
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(TetGen REQUIRED)
# TBB must come first: VTK and OpenVDB otherwise define clashing TBB targets.
find_package(TBB CONFIG REQUIRED)
find_package(OpenVDB REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOLegacy FiltersVerdict FiltersGeneral)
find_package(CGAL REQUIRED)
# Debian ships the C and the C++ build of NLopt under one package name; take the C++ one.
find_package(NLopt CONFIG REQUIRED HINTS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Some package configurations above switch shared libraries on; polyhex links statically into one binary.
set(BUILD_SHARED_LIBS OFF)

function(polyhex_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()

configure_file(core/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/polyhex/version.h @ONLY)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(surface)
add_subdirectory(volume)
add_subdirectory(hexmesh)
add_subdirectory(examples)
add_subdirectory(apps)

if(POLYHEX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
