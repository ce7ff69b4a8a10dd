add_library(polyhex_hexmesh
  hex_quality.cpp
  tet_locator.cpp
  grid_density.cpp
  hex_extraction.cpp
  boundary_projection.cpp
  hex_optimization.cpp
  quad_smoothing.cpp
  quad_untangling.cpp
  surface_fidelity.cpp
  hex_pipeline.cpp)
add_library(polyhex::hexmesh ALIAS polyhex_hexmesh)
target_link_libraries(polyhex_hexmesh PUBLIC polyhex::volume)
polyhex_warnings(polyhex_hexmesh)
