add_executable(peridot main.cpp post_cracks.cpp post_impact.cpp post_compare.cpp post_fragments.cpp
  import_peridigm.cpp)
target_link_libraries(peridot PRIVATE peridot_core CLI11::CLI11)
