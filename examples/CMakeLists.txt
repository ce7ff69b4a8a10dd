add_library(polyhex_examples
  example_solids.cpp)
add_library(polyhex::examples ALIAS polyhex_examples)
target_link_libraries(polyhex_examples PUBLIC polyhex::surface)
polyhex_warnings(polyhex_examples)
