#include "core/openmp_runtime.hpp"

#include <dlfcn.h>
#include <omp.h>

#include <filesystem>

namespace mpsoil {

std::string openmp_runtime() {
  Dl_info info{};
  // The address of the function as this program calls it: the runtime's
  // own, wherever the dynamic linker found it.
  const auto fn = reinterpret_cast<void*>(&omp_get_num_threads);
  if (dladdr(fn, &info) == 0 || info.dli_fname == nullptr) return "unknown";
  return std::filesystem::path(info.dli_fname).filename().string();
}

}  // namespace mpsoil
