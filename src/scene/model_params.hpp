#pragma once
// The model's parameters (models/make_model.hpp): the disks of [system], the contact law of
// [contact], the agitation of [agitation], the Verlet skin of [neighbours] and run.seed (the
// kicks' stream). Read by src/scene/scene.cpp; the geometry of the disks in a box (their area,
// close packing, validate_box) is here for everyone who places them (the scene's reader, the
// simulation's start, the compression).
#include "src/scene/calibration_params.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace granudiff {

struct AgitationParams {
  double gamma;                  // background damping rate: force -m gamma v
  double Gamma;                  // kick strength: impulse sqrt(Gamma dt) R per step, <R . R> = 1
                                 // (with a calibration: the free-disk guess 4 m gamma T; with
                                 // Gamma_from: NaN until the run layer reads the file)
  std::string noise = "uniform"; // distribution of R: "uniform" or "gaussian"
  std::optional<CalibrationParams> calibration; // set by agitation.temperature
  std::string Gamma_from; // agitation.Gamma_from: a run file whose calibrated Gamma to use; ""
};

// Total area of n disks, n/2 of radius r_small and n - n/2 of radius r_large.
inline double area_of_disks(int n, double r_small, double r_large) {
  return M_PI * (n / 2 * r_small * r_small + (n - n / 2) * r_large * r_large);
}

struct ModelParams {
  int n = 0;                                       // disks: N/2 small, N - N/2 large
  double r_small = 0.5, r_large = 0.7, mass = 1.0; // radii, and the mass of every disk
  double kn = 2e5, kt = 2e5, mu = 0.1, gamma_n = 5.0;
  std::optional<AgitationParams> agitation; // absent: no damping and no kicks
  double skin = 0.3;
  std::uint64_t seed = 0;
  std::string normal = "hertz"; // contact.normal: one of normal_law_names()
  bool frictional() const { return mu > 0 && kt > 0; }
  // Total area of the disks (N/2 small, N - N/2 large).
  double disk_area() const { return area_of_disks(n, r_small, r_large); }
};

// The normal laws contact.normal may name, in the order of their rows; registered once, by the
// model's factory (models/make_model.cpp).
class NormalLaws {
public:
  explicit NormalLaws(std::vector<std::string> names);
};
const std::vector<std::string>& normal_law_names();

// The close-packing fraction of disks, pi / (2 sqrt 3), an upper bound for every area fraction.
inline constexpr double kClosePacking = 0.9069;

// Geometry checks that need the box lx x ly (it may come from a packing file): the disks must
// cover less than 0.9069 of it, and a periodic side must exceed twice the listing range.
// InputError naming system.box otherwise.
void validate_box(const ModelParams& disks, double lx, double ly, bool periodic);

} // namespace granudiff
