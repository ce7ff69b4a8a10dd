add_library(polyhex_io
  text_scanner.cpp
  atomic_file.cpp
  obj_format.cpp
  off_format.cpp
  stl_format.cpp
  ply_format.cpp
  surface_builder.cpp
  surface_io.cpp
  medit_format.cpp
  gmsh_format.cpp
  vtk_legacy_format.cpp
  abaqus_format.cpp
  vtk_xml_format.cpp
  mesh_io.cpp
  surface_validation.cpp)
add_library(polyhex::io ALIAS polyhex_io)
target_link_libraries(polyhex_io PUBLIC polyhex::core
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
polyhex_warnings(polyhex_io)
