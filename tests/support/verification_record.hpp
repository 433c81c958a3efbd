#pragma once
// Verification tests record what they measured so that docs/VERIFICATION.md
// can be regenerated from the runs (scripts/gen-verification.py), never
// typed by hand. Each record is one JSON file in the build tree's
// verification/ folder, named after the case.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace mpsoil::testing {

// `record` should hold at least: "title", "quantity", "measured", "exact"
// (or "reference"), "error", "tolerance" and "passed"; "notes" and "table"
// (a list of rows, each an object) are optional, and "columns" (the table's
// column names in the order to show them: the rows' keys come out sorted).
inline void record_verification(const std::string& name, nlohmann::json record) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(MPSOIL_VERIFICATION_DIR);
  fs::create_directories(dir);
  record["case"] = name;
  std::ofstream(dir / (name + ".json")) << record.dump(2) << "\n";
}

}  // namespace mpsoil::testing
