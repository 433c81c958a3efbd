#include <fmt/format.h>

#include <cstdio>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "lab/calibration/calibration_spec.hpp"
#include "lab/sweep/sweep_spec.hpp"
#include "lab/uct/uct_spec.hpp"
#include "scenario/reference_docs.hpp"

namespace mpsoil::app {

int docs_command(const std::string& topic) {
  if (topic != "scenario") throw InputError("mpsoil docs: unknown topic '" + topic + "'; topics: scenario");
  std::string md = scenario_reference_markdown();
  // The UCT front end's own section (lab/uct sits on top of the scenario).
  md += fmt::format("### [uct] (UCT files: `mpsoil uct FILE`)\n\n{}\n\n", uct::uct_schema().doc);
  schema_table_markdown(md, uct::uct_schema());
  md += fmt::format("### [calibrate] (calibration files: `mpsoil calibrate FILE`)\n\n{}\n\n",
                    calibration::calibrate_schema().doc);
  schema_table_markdown(md, calibration::calibrate_schema());
  md += fmt::format("### [[calibrate.targets]] (joint calibrations)\n\n{}\n\n",
                    calibration::calibrate_target_schema().doc);
  schema_table_markdown(md, calibration::calibrate_target_schema());
  md += fmt::format("### [sweep] (study files: `mpsoil sweep FILE`)\n\n{}\n\n", sweep::sweep_schema().doc);
  schema_table_markdown(md, sweep::sweep_schema());
  std::fwrite(md.data(), 1, md.size(), stdout);
  return kExitSuccess;
}

}  // namespace mpsoil::app
