# Fuzz targets for the input readers (one LLVMFuzzerTestOneInput per file):
#   units     unit strings                     units::parse_quantity / parse_as
#   scenario  scenario TOML + --set overrides  load_scenario_text
#   uct       UCT TOML + --set overrides       uct::load_uct_text
#   stl       STL bytes + mesh check           parse_stl, check_mesh
#   curve     measured-curve CSV bytes         uct::parse_measured_curve (both strain
#                                              orders), uct::interpolate
# MPSOIL_BUILD_FUZZ (clang, the `fuzz` preset) links them with libFuzzer as
# fuzz_<target>. With the test suite each one is also built with the normal
# compiler and replay_main.cpp as fuzz_<target>_replay, and the committed
# corpus and crash reproducers (corpus/<target>, regressions/<target>) are
# replayed through it as the tests fuzz.replay.<target>.
set(MPSOIL_FUZZ_TARGETS units scenario uct stl curve)

foreach(t ${MPSOIL_FUZZ_TARGETS})
  if(MPSOIL_BUILD_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE mpsoil_lib mpsoil_warnings)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
  if(MPSOIL_BUILD_TESTS)
    add_executable(fuzz_${t}_replay fuzz_${t}.cpp replay_main.cpp)
    target_link_libraries(fuzz_${t}_replay PRIVATE mpsoil_lib mpsoil_warnings)
    set(dirs)
    foreach(d corpus regressions)
      if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/${t})
        list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/${d}/${t})
      endif()
    endforeach()
    if(dirs)
      add_test(NAME fuzz.replay.${t} COMMAND fuzz_${t}_replay ${dirs})
      set_tests_properties(fuzz.replay.${t} PROPERTIES TIMEOUT 300 LABELS fuzz)
    endif()
  endif()
endforeach()

# A short real libFuzzer run, about 20 s in all (4 s per target), when the
# fuzz preset has been built (build/fuzz, clang); skipped (77) otherwise. The
# long runs are scripts/reliability-evidence.sh --steps fuzz (docs/RELIABILITY.md).
if(MPSOIL_BUILD_TESTS)
  add_test(NAME fuzz.libfuzzer_short COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh smoke 4)
  set_tests_properties(fuzz.libfuzzer_short PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS fuzz)
endif()
