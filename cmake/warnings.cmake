# Warning flags shared by every mpsoil target.
add_library(mpsoil_warnings INTERFACE)
target_compile_options(mpsoil_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null)
if(MPSOIL_WERROR)
  target_compile_options(mpsoil_warnings INTERFACE -Werror)
endif()
