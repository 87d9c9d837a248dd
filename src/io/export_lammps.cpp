#include "src/io/export_lammps.hpp"

#include "src/core/box.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>

namespace granudiff::io {

void write_lammps_data(const PackingRecord& p, const std::string& title, const std::string& out) {
  const long n = p.position.cols();
  std::ofstream f(out);
  if (!f) throw std::runtime_error(out + ": cannot write");
  char line[512];
  f << "LAMMPS data file (granudiff export --format lammps) from " << title << "\n\n";
  f << n << " atoms\n2 atom types\n\n";
  std::snprintf(line, sizeof line, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n-0.5 0.5 zlo zhi\n\n", p.lx,
                p.ly);
  f << line << "Atoms # sphere\n\n";
  for (long i = 0; i < n; ++i) {
    const double r = p.radius[i];
    std::snprintf(line, sizeof line, "%ld %d %.17g %.17g %.17g %.17g 0\n", i + 1, i < n / 2 ? 1 : 2,
                  2 * r, 1.0 / (std::numbers::pi * r * r), wrap(p.position(0, i), p.lx),
                  wrap(p.position(1, i), p.ly));
    f << line;
  }
  f << "\nVelocities\n\n";
  for (long i = 0; i < n; ++i) {
    const bool v = p.velocity.size() > 0;
    std::snprintf(line, sizeof line, "%ld %.17g %.17g 0 0 0 %.17g\n", i + 1,
                  v ? p.velocity(0, i) : 0.0, v ? p.velocity(1, i) : 0.0, v ? p.omega[i] : 0.0);
    f << line;
  }
  if (!f.flush()) throw std::runtime_error(out + ": write failed");
}

void export_lammps(const std::string& file, const std::string& out) {
  std::string kind;
  const PackingRecord p = read_start(file, kind, "export");
  write_lammps_data(p, file, out);
}

} // namespace granudiff::io
