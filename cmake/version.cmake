# Records the version and the git revision at configure time into a
# generated header, so run.json can say which code produced a result.
execute_process(
  COMMAND git -C ${CMAKE_SOURCE_DIR} describe --always --dirty --abbrev=12
  OUTPUT_VARIABLE MPSOIL_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MPSOIL_GIT_REVISION)
  set(MPSOIL_GIT_REVISION "unknown")
endif()
configure_file(${CMAKE_SOURCE_DIR}/cmake/build_info.hpp.in
               ${CMAKE_BINARY_DIR}/generated/mpsoil/build_info.hpp @ONLY)
