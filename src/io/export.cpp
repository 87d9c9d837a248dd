#include "src/io/export.hpp"

#include "src/core/box.hpp"
#include "src/io/hdf5_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace granudiff::io {

namespace {

struct Trajectory {
  h5::DoubleArray time, step, position, velocity, omega, radius;
  double lx = 0, ly = 0;
  std::size_t frames = 0, n = 0;
};

Trajectory read_trajectory(const std::string& path, bool data) {
  const h5::Handle file = h5::open_file_readonly(path);
  if (!h5::exists(file.get(), "trajectory"))
    throw std::runtime_error(path + ": no /trajectory (run with run.trajectory_every > 0)");
  const h5::Handle g = h5::open_group(file.get(), "trajectory");
  const h5::Handle fin = h5::open_group(file.get(), "final");
  Trajectory t;
  // The box is constant in a run: /final box (every run file has it).
  const auto box = h5::read_doubles_attribute(fin.get(), "box");
  if (box.size() != 2) throw std::runtime_error(path + ": /final box is not [Lx, Ly]");
  t.lx = box[0], t.ly = box[1];
  t.time = h5::read_doubles(g.get(), "time");
  t.step = h5::read_doubles(g.get(), "step");
  t.radius = h5::read_doubles(fin.get(), "radius");
  t.frames = t.time.data.size();
  t.n = t.radius.data.size();
  if (data) {
    t.position = h5::read_doubles(g.get(), "position");
    t.velocity = h5::read_doubles(g.get(), "velocity");
    t.omega = h5::read_doubles(g.get(), "omega");
    if (t.position.data.size() != t.frames * t.n * 2 ||
        t.velocity.data.size() != t.frames * t.n * 2 || t.omega.data.size() != t.frames * t.n)
      throw std::runtime_error(path + ": /trajectory datasets of inconsistent shapes");
  }
  return t;
}

std::ofstream open_out(const std::string& out) {
  std::ofstream f(out);
  if (!f) throw std::runtime_error("cannot write " + out);
  return f;
}

} // namespace

void export_xyz(const std::string& run_file, const std::string& out) {
  const Trajectory t = read_trajectory(run_file, true);
  std::ofstream f = open_out(out);
  char line[512];
  for (std::size_t fr = 0; fr < t.frames; ++fr) {
    f << t.n << "\n";
    std::snprintf(line, sizeof line,
                  "Lattice=\"%.17g 0 0 0 %.17g 0 0 0 1\" "
                  "Properties=species:S:1:pos:R:2:radius:R:1:velo:R:2:omega:R:1 Time=%.17g "
                  "Step=%lld pbc=\"T T F\"\n",
                  t.lx, t.ly, t.time.data[fr], (long long)t.step.data[fr]);
    f << line;
    for (std::size_t i = 0; i < t.n; ++i) {
      const std::size_t k = fr * t.n + i;
      std::snprintf(line, sizeof line, "%s %.17g %.17g %.17g %.17g %.17g %.17g\n",
                    i < t.n / 2 ? "small" : "large", wrap(t.position.data[2 * k], t.lx),
                    wrap(t.position.data[2 * k + 1], t.ly), t.radius.data[i],
                    t.velocity.data[2 * k], t.velocity.data[2 * k + 1], t.omega.data[k]);
      f << line;
    }
  }
  if (!f.flush()) throw std::runtime_error("cannot write " + out);
}

void export_xdmf(const std::string& run_file, const std::string& out) {
  const Trajectory t = read_trajectory(run_file, false);
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(fs::path(out)).parent_path();
  const std::string h5 = fs::relative(fs::absolute(run_file), dir).generic_string();
  const std::string F = std::to_string(t.frames), N = std::to_string(t.n);
  auto slab = [&](std::size_t fr, const std::string& name, bool pair) {
    const std::string rec = pair ? " 2" : "";
    const std::string start = std::to_string(fr) + " 0" + (pair ? " 0" : "");
    const std::string ones = pair ? "1 1 1" : "1 1";
    const std::string count = "1 " + N + rec;
    return "          <DataItem ItemType=\"HyperSlab\" Dimensions=\"" + N + rec +
           "\" Type=\"HyperSlab\">\n"
           "            <DataItem Dimensions=\"3 " +
           std::string(pair ? "3" : "2") + "\" Format=\"XML\">" + start + " " + ones + " " + count +
           "</DataItem>\n"
           "            <DataItem Dimensions=\"" +
           F + " " + N + rec + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + h5 +
           ":/trajectory/" + name + "</DataItem>\n          </DataItem>\n";
  };
  std::ofstream f = open_out(out);
  f << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
       "<Xdmf Version=\"3.0\">\n  <Domain>\n"
       "    <Grid Name=\"trajectory\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  char time[64];
  for (std::size_t fr = 0; fr < t.frames; ++fr) {
    std::snprintf(time, sizeof time, "%.17g", t.time.data[fr]);
    f << "      <Grid Name=\"frame_" << fr << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << time << "\"/>\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << N
      << "\" NodesPerElement=\"1\"/>\n"
      << "        <Geometry GeometryType=\"XY\">\n"
      << slab(fr, "position", true) << "        </Geometry>\n"
      << "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "          <DataItem Dimensions=\"" << N
      << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5
      << ":/final/radius</DataItem>\n        </Attribute>\n"
      << "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
      << slab(fr, "velocity", true) << "        </Attribute>\n"
      << "        <Attribute Name=\"omega\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << slab(fr, "omega", false) << "        </Attribute>\n      </Grid>\n";
  }
  f << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  if (!f.flush()) throw std::runtime_error("cannot write " + out);
}

} // namespace granudiff::io
