#pragma once
// One plot of the stress-strain curves of many trials (a calibration's
// search, a sweep's points), with reference curves (target, measured).
#include <filesystem>
#include <string>
#include <vector>

#include "lab/trials/trial.hpp"
#include "output/svg_plot.hpp"

namespace mpsoil::trials {

struct CurvePlot {
  lab::CurveSpec curve;  // the test's curve: which file and columns, and the axes
  std::string title;
  int dimension = 3;                   // the y label says "plane strain" in 2-D
  std::vector<std::string> labels;     // one per trial
  int highlight = -1;                  // a trial drawn bold (the fitted one)
  std::vector<PlotSeries> references;  // target, measured curves
  std::vector<PlotMarker> markers;
};

std::string trial_curves_svg(const CurvePlot& plot, const std::vector<TrialResult>& trials,
                             const std::filesystem::path& study_dir);

}  // namespace mpsoil::trials
