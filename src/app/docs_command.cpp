#include <cstdio>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "scenario/reference_docs.hpp"

namespace mpsoil::app {

int docs_command(const std::string& topic) {
  if (topic != "scenario") throw InputError("mpsoil docs: unknown topic '" + topic + "'; topics: scenario");
  const std::string md = scenario_reference_markdown();
  std::fwrite(md.data(), 1, md.size(), stdout);
  return kExitSuccess;
}

}  // namespace mpsoil::app
