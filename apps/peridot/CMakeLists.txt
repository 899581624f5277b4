include(GNUInstallDirs)
add_executable(peridot main.cpp post_commands.cpp post_cracks.cpp post_impact.cpp post_compare.cpp
               post_fragments.cpp post_plot.cpp import_peridigm.cpp post_jintegral.cpp)
target_link_libraries(peridot PRIVATE peridot_core CLI11::CLI11)
install(TARGETS peridot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `peridot post plot` and `post fragments` draw with matplotlib: they run python/peridot/plot.py
# and plot_fragments.py with Debian's python3 (or the first python3 on PATH). cmake --install puts
# the scripts in PREFIX/share/peridot.
find_program(PERIDOT_PLOT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT PERIDOT_PLOT_PYTHON)
  set(PERIDOT_PLOT_PYTHON python3)
endif()
target_compile_definitions(peridot PRIVATE
  PERIDOT_PLOT_SCRIPT_SOURCE="${PROJECT_SOURCE_DIR}/python/peridot/plot.py"
  PERIDOT_PLOT_PYTHON="${PERIDOT_PLOT_PYTHON}")
install(FILES ${PROJECT_SOURCE_DIR}/python/peridot/plot.py
              ${PROJECT_SOURCE_DIR}/python/peridot/plot_fragments.py DESTINATION ${CMAKE_INSTALL_DATADIR}/peridot)
