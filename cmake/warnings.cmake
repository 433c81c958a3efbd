# Warning flags shared by every mpsoil target.
add_library(mpsoil_warnings INTERFACE)
target_compile_options(mpsoil_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null
  # Designated initialisers deliberately name only some members.
  -Wno-missing-field-initializers)
if(MPSOIL_WERROR)
  target_compile_options(mpsoil_warnings INTERFACE -Werror)
endif()
# GCC 12 reports false -Wrestrict errors inside libstdc++'s std::string
# concatenation at -O3 (GCC bug 105329); silence that one check there only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mpsoil_warnings INTERFACE -Wno-restrict)
endif()
