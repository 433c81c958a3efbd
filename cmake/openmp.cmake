# The OpenMP runtime, as the target mpsoil_openmp.
#
# GCC compiles the pragmas into calls of the GNU runtime's entry points
# (GOMP_parallel, GOMP_barrier, GOMP_single_start, ...). Its own libgomp
# ends every barrier, and so every parallel region's fork and join, with a
# futex system call even when the other threads are spinning: 1.3 us a
# barrier and 2.9 us a region for two threads on the 2-core VM of
# docs/PERFORMANCE.md, where a 2-D dam-break step opens some 75 regions.
# LLVM's libomp implements the same entry points (it is built to run GCC's
# objects) and wakes spinning threads with a store: 0.8 us and 1.4 us. So
# GCC builds link libomp unless MPSOIL_OPENMP_RUNTIME=gnu. Clang builds
# (the tsan and fuzz presets) use its own -fopenmp, which is libomp.
set(MPSOIL_OPENMP_RUNTIME "llvm" CACHE STRING "OpenMP runtime of a GCC build: llvm (libomp) or gnu (libgomp)")
set_property(CACHE MPSOIL_OPENMP_RUNTIME PROPERTY STRINGS llvm gnu)
if(NOT MPSOIL_OPENMP_RUNTIME MATCHES "^(llvm|gnu)$")
  message(FATAL_ERROR "MPSOIL_OPENMP_RUNTIME is '${MPSOIL_OPENMP_RUNTIME}'; allowed: llvm, gnu")
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(mpsoil_openmp INTERFACE)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND MPSOIL_OPENMP_RUNTIME STREQUAL "llvm")
  find_package(Threads REQUIRED)
  # The runtime itself (Debian's libomp5-14, scripts/install-deps.sh), so
  # that a build needs neither libomp-14-dev nor the LLVM it pulls in; GCC's
  # omp.h declares the same API.
  find_library(MPSOIL_LIBOMP NAMES libomp.so.5 omp HINTS /usr/lib/llvm-14/lib)
  if(NOT MPSOIL_LIBOMP)
    message(FATAL_ERROR "LLVM's OpenMP runtime (libomp.so.5) not found: install libomp5-14 "
                        "(scripts/install-deps.sh), or configure with -DMPSOIL_OPENMP_RUNTIME=gnu")
  endif()
  # -fopenmp for the compiler only: at the link it would add libgomp.
  target_compile_options(mpsoil_openmp INTERFACE -fopenmp)
  target_link_libraries(mpsoil_openmp INTERFACE ${MPSOIL_LIBOMP} Threads::Threads)
  set(MPSOIL_OPENMP_DESCRIPTION "LLVM libomp (${MPSOIL_LIBOMP}) under GCC")
else()
  target_link_libraries(mpsoil_openmp INTERFACE OpenMP::OpenMP_CXX)
  set(MPSOIL_OPENMP_DESCRIPTION "the compiler's own (${OpenMP_CXX_LIB_NAMES})")
endif()
message(STATUS "OpenMP runtime: ${MPSOIL_OPENMP_DESCRIPTION}")
