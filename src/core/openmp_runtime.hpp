#pragma once
// Which OpenMP runtime this process runs on, for run.json: GCC builds link
// LLVM's libomp unless configured otherwise (cmake/openmp.cmake), and
// LD_PRELOAD can swap it, so the answer is looked up, not assumed.
#include <string>

namespace mpsoil {

// The file name of the shared library that provides omp_get_num_threads
// (e.g. "libomp.so.5", "libgomp.so.1"), or "unknown".
std::string openmp_runtime();

}  // namespace mpsoil
