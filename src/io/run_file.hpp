#pragma once
// Reading back what a run file records (README "Output"): the calibrated Gamma of an earlier run
// (agitation.Gamma_from). Writing is done by src/run/run_scene.cpp through OutputFile, the
// observers' groups and src/io/packing_file.hpp (/final, /preparation).
#include <string>

namespace granudiff {

// The calibrated, frozen Gamma of a run file: /calibration attribute Gamma, or for a run that
// took its Gamma from another file (agitation.Gamma_from, /run Gamma_source a path) its /run
// Gamma, so a chain of continuations leads back to the calibration. InputError naming `key` for
// a file that is not a run file, or whose Gamma was the scene's.
double read_calibrated_Gamma(const std::string& path, const std::string& key);

} // namespace granudiff
