add_executable(polyhex
  main.cpp
  cmd_check.cpp
  cmd_quality.cpp
  cmd_convert.cpp
  cmd_example.cpp
  cmd_polycube.cpp
  cmd_volmap.cpp
  cmd_hex.cpp
  cmd_common.cpp
  report.cpp)
target_link_libraries(polyhex PRIVATE polyhex::hexmesh polyhex::examples CLI11::CLI11 nlohmann_json::nlohmann_json)
polyhex_warnings(polyhex)
install(TARGETS polyhex RUNTIME DESTINATION bin)
