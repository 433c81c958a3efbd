// The list of lab tests. Registration is explicit (not by static
// initialisers) so that a test in a static library is never dropped by the
// linker, as for the material models (models/registry.cpp).
#include <array>

#include "lab/lab_test.hpp"
#include "lab/uct/uct_test.hpp"

namespace mpsoil::lab {

std::span<const LabTestInfo> lab_tests() {
  static const std::array tests = {uct::uct_test_info()};
  return tests;
}

const LabTestInfo* find_lab_test(std::string_view name) {
  for (const auto& t : lab_tests())
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<std::string> lab_test_names() {
  std::vector<std::string> names;
  for (const auto& t : lab_tests()) names.push_back(t.name);
  return names;
}

const ResultSpec* LabTestInfo::find_result(std::string_view key) const {
  for (const ResultSpec& r : results)
    if (r.key == key) return &r;
  return nullptr;
}

}  // namespace mpsoil::lab
