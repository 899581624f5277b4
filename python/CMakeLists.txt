# The `peridot` Python module: python/peridot (the package users import) around _peridot, the
# C++ core bound with pybind11. Built when pybind11 and Python's headers are found (Debian:
# pybind11-dev, python3-dev); importable from the build tree (PYTHONPATH=BUILD/python) and
# installed by `cmake --install` into Python's platform site-packages.
set(PYBIND11_FINDPYTHON ON)
# Debian's python3 by default (the interpreter that python3-numpy and pybind11-dev serve), not
# whatever python3 comes first on PATH; -DPython_EXECUTABLE=... picks another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "Peridot Python module: off (pybind11 not found; Debian: pybind11-dev python3-dev)")
  return()
endif()
message(STATUS "Peridot Python module: on (${Python_EXECUTABLE})")
set(PERIDOT_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

# The extension links the core library into a shared object: the core is then built
# position-independent (as Debian's default -fPIE builds the executables anyway).
set_target_properties(peridot_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
pybind11_add_module(_peridot _peridot.cpp)
target_link_libraries(_peridot PRIVATE peridot_core)
# The package folder in the build tree: the extension next to copies of the .py files.
set(pkg ${CMAKE_CURRENT_BINARY_DIR}/peridot)
set_target_properties(_peridot PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg})
file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/peridot/*.py)
foreach(f ${py_sources})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${pkg}/${name} COPYONLY)
endforeach()

# cmake --install: PREFIX/lib/pythonX.Y/dist-packages/peridot, which Debian's python3 reads for
# the default prefix /usr/local (another prefix: add that folder to PYTHONPATH).
set(PERIDOT_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages" CACHE STRING
    "Where cmake --install puts the peridot package, relative to the install prefix")
install(TARGETS _peridot LIBRARY DESTINATION ${PERIDOT_PYTHON_INSTALL_DIR}/peridot)
install(FILES ${py_sources} DESTINATION ${PERIDOT_PYTHON_INSTALL_DIR}/peridot)
