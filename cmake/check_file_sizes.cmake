# The size check (CTest: FileSizes.NoSourceFileOver600Lines): no file in src/ has more than
# MAX_LINES lines (600, a house rule: a file that grows past it has more than one job and wants
# splitting along its seams). Fails naming each file over the limit and its line count.
#
# Usage, from anywhere: cmake -P cmake/check_file_sizes.cmake [-DROOT=<repository root>]
# [-DMAX_LINES=600] (the -D options go before -P). A CMake script, like the layers' check, so
# that it needs nothing that the build does not.
cmake_minimum_required(VERSION 3.20)

if(NOT DEFINED ROOT)
  get_filename_component(ROOT "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
endif()
if(NOT DEFINED MAX_LINES)
  set(MAX_LINES 600)
endif()
if(NOT IS_DIRECTORY "${ROOT}/src")
  message(FATAL_ERROR "no folder ${ROOT}/src")
endif()

file(GLOB_RECURSE files LIST_DIRECTORIES false RELATIVE "${ROOT}" "${ROOT}/src/*")
list(SORT files)
set(problems "")
set(largest 0)
foreach(file IN LISTS files)
  file(READ "${ROOT}/${file}" text)
  # Lines as `wc -l` counts them, plus a last line without its newline.
  string(REGEX REPLACE "[^\n]" "" newlines "${text}")
  string(LENGTH "${newlines}" lines)
  if(NOT text STREQUAL "" AND NOT text MATCHES "\n$")
    math(EXPR lines "${lines} + 1")
  endif()
  if(lines GREATER largest)
    set(largest ${lines})
  endif()
  if(lines GREATER MAX_LINES)
    list(APPEND problems "${file}: ${lines} lines")
  endif()
endforeach()

list(LENGTH files count)
if(problems)
  list(LENGTH problems over)
  string(REPLACE ";" "\n  " problems "${problems}")
  message(FATAL_ERROR "${over} file(s) in src/ over ${MAX_LINES} lines (split them along their seams):\n  ${problems}")
endif()
message(STATUS "file sizes: ${count} files in src/, the largest ${largest} lines (limit ${MAX_LINES})")
