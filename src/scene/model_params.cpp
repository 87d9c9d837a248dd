#include "src/scene/model_params.hpp"

#include "src/core/errors.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace granudiff {

namespace {
std::vector<std::string>& laws() {
  static std::vector<std::string> names;
  return names;
}
} // namespace

NormalLaws::NormalLaws(std::vector<std::string> names) {
  if (!laws().empty()) throw std::logic_error("the normal laws are registered twice");
  laws() = std::move(names);
}

const std::vector<std::string>& normal_law_names() {
  return laws();
}

void validate_box(const ModelParams& s, double lx, double ly, bool periodic) {
  if (s.disk_area() >= kClosePacking * lx * ly)
    throw InputError("system.box", "[" + std::to_string(lx) + ", " + std::to_string(ly) + "]",
                     "too small: the disks would cover more than the close-packing fraction "
                     "0.9069 of it");
  if (periodic) {
    // The minimum image must be unique for every listed pair: a side must exceed twice the
    // largest listing range (two-disk scenes list their pair without a skin).
    const double r_max = std::max(s.r_small, s.r_large);
    const bool two = s.n == 2;
    const double need = 2 * (2 * r_max + (two ? 0.0 : s.skin));
    if (std::min(lx, ly) <= need)
      throw InputError("system.box", "[" + std::to_string(lx) + ", " + std::to_string(ly) + "]",
                       std::string("too small: a periodic side must exceed ") +
                           (two ? "2 (2 R_max)" : "2 (2 R_max + neighbours.skin)") + " = " +
                           std::to_string(need));
  }
}

} // namespace granudiff
