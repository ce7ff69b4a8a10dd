add_library(polyhex_surface
  level_set.cpp
  voxel_set.cpp
  polycube_domain.cpp
  polycube_seed.cpp
  staircase_simplification.cpp
  surface_layout.cpp
  patch_map.cpp
  map_energy.cpp
  projected_gradient.cpp
  domain_optimization.cpp
  derivative_free.cpp
  corner_optimization.cpp
  map_smoothing.cpp
  polycube_map.cpp
  common_polycube.cpp)
add_library(polyhex::surface ALIAS polyhex_surface)
target_link_libraries(polyhex_surface PUBLIC polyhex::io
  PRIVATE OpenVDB::openvdb TBB::tbb NLopt::nlopt_cxx)
polyhex_warnings(polyhex_surface)
