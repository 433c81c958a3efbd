#pragma once
// The unconfined compression test as a registered lab test
// (lab/lab_test.hpp): its command and section "uct", its results and its
// curve. The keys of the results are written here once and read by the
// test's summary.json writer (lab/uct/uct_run.cpp) and by the studies.
#include "lab/lab_test.hpp"

namespace mpsoil::uct {

inline constexpr const char* kStrengthResult = "qu_Pa";              // q_u [Pa]
inline constexpr const char* kFailureStrainResult = "strain_at_qu";  // eps_f [-]
inline constexpr const char* kE50Result = "E50_Pa";                  // E50 [Pa]

lab::LabTestInfo uct_test_info();

}  // namespace mpsoil::uct
