add_library(polyhex_core
  mesh.cpp
  subdivision.cpp
  topology.cpp
  exact_geometry.cpp
  cholesky_solver.cpp
  parallel.cpp
  progress.cpp)
add_library(polyhex::core ALIAS polyhex_core)
target_include_directories(polyhex_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(polyhex_core PUBLIC Eigen3::Eigen PRIVATE CHOLMOD::CHOLMOD CGAL::CGAL TBB::tbb)
polyhex_warnings(polyhex_core)
