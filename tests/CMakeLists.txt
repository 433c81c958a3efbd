find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE MPSOIL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(mpsoil_tests ${MPSOIL_TEST_SOURCES})
target_link_libraries(mpsoil_tests PRIVATE mpsoil_lib GTest::gtest GTest::gtest_main mpsoil_warnings)
target_compile_definitions(mpsoil_tests PRIVATE
  MPSOIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MPSOIL_BINARY="$<TARGET_FILE:mpsoil>"
  MPSOIL_VERIFICATION_DIR="${CMAKE_BINARY_DIR}/verification")
add_dependencies(mpsoil_tests mpsoil)
# ctest -j runs several multi-threaded tests at once: OpenMP threads that
# spin at barriers on a busy core wait a whole scheduler slice each time (a
# 2-D dam break ran 13x slower so), so the tests' threads sleep instead.
set(MPSOIL_TEST_ENV "OMP_WAIT_POLICY=PASSIVE")
gtest_discover_tests(mpsoil_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "${MPSOIL_TEST_ENV}")

# Tests that drive the CLI binary or external tools live in tests/cli.
file(GLOB MPSOIL_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${MPSOIL_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:mpsoil> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ENVIRONMENT "${MPSOIL_TEST_ENV}")
endforeach()
