include(GoogleTest)

# Shared helpers for tests: paths to ../shared, a scratch directory, small generated meshes.
add_library(polyhex_test_support STATIC support/test_support.cpp)
target_link_libraries(polyhex_test_support PUBLIC polyhex::core GTest::gtest)
target_compile_definitions(polyhex_test_support PUBLIC
  POLYHEX_SHARED_DIR="${POLYHEX_SHARED_DIR}"
  POLYHEX_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  POLYHEX_BINARY="$<TARGET_FILE:polyhex>")
target_include_directories(polyhex_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(polyhex_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE polyhex_test_support GTest::gtest_main ${ARG_LIBS})
  polyhex_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

polyhex_test(core_tests
  SOURCES core/mesh_test.cpp core/subdivision_test.cpp core/topology_test.cpp core/cholesky_solver_test.cpp core/exact_geometry_test.cpp
  LIBS polyhex::core)
polyhex_test(io_tests
  SOURCES io/surface_io_test.cpp io/bad_input_test.cpp io/volume_io_test.cpp io/surface_validation_test.cpp
          io/real_meshes_test.cpp
  LIBS polyhex::io VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy)
polyhex_test(hexmesh_tests
  SOURCES hexmesh/hex_quality_test.cpp hexmesh/hex_extraction_test.cpp hexmesh/grid_density_test.cpp hexmesh/hex_optimization_test.cpp hexmesh/surface_fidelity_test.cpp
          hexmesh/boundary_projection_test.cpp hexmesh/quad_smoothing_test.cpp hexmesh/quad_untangling_test.cpp
          hexmesh/hex_pipeline_test.cpp
  LIBS polyhex::hexmesh polyhex::examples VTK::CommonCore VTK::CommonDataModel VTK::FiltersVerdict)
polyhex_test(surface_tests
  SOURCES surface/level_set_test.cpp surface/polycube_domain_test.cpp surface/polycube_seed_test.cpp surface/polycube_map_test.cpp surface/optimization_test.cpp
          surface/staircase_simplification_test.cpp surface/common_polycube_test.cpp
  LIBS polyhex::surface polyhex::examples polyhex::io)
polyhex_test(volume_tests
  SOURCES volume/tetrahedralize_test.cpp volume/tet_laplacian_test.cpp volume/harmonic_map_test.cpp volume/presplit_test.cpp volume/lbfgs_test.cpp volume/barrier_energy_test.cpp volume/untangle_test.cpp volume/volume_map_test.cpp
          volume/needle_split_test.cpp volume/locked_refinement_test.cpp
  LIBS polyhex::volume polyhex::examples polyhex::io)
polyhex_test(apps_tests
  SOURCES apps/cli_test.cpp apps/volmap_cli_test.cpp
  LIBS polyhex::io)
add_dependencies(apps_tests polyhex)
