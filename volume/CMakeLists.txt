add_library(polyhex_volume
  tetrahedralize.cpp
  tet_laplacian.cpp
  harmonic_map.cpp
  presplit.cpp
  locked_refinement.cpp
  needle_split.cpp
  lbfgs.cpp
  barrier_energy.cpp
  untangle.cpp
  volume_map.cpp)
add_library(polyhex::volume ALIAS polyhex_volume)
target_link_libraries(polyhex_volume PUBLIC polyhex::surface PRIVATE TetGen::TetGen)
polyhex_warnings(polyhex_volume)
