// What the pair loop's gathers cost by themselves, and whether one record per disk would cut it,
// for the large-N limit (studies/bench/PROFILE.md, "Round fourteen"): a skeleton of the loop over
// a start file's real pair list in list order (each pair reads both disks' position, velocity and
// spin, and adds a force and torque to both when they are within 1.2), with the code's 512-pair
// prefetch of j from 1e5 disks, in two layouts:
//  - soa: five arrays (positions, velocities, spins, forces, torques), granudiff's layout (five
//    lines a gathered disk);
//  - aos: one 64-byte record per disk (x, y, vx, vy, w, fx, fy, tau), one line a gathered disk.
// Prints ns per pair and per disk of each, the median of 5 rounds.
//
//   build/gather_layout build/bench/warm-N.h5 [passes]
#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

struct alignas(64) Disk {
  double x, y, vx, vy, w, fx, fy, tau;
};

// The dataset `name` of `file` as `type` values (its size from its dataspace).
// The start file's group: /packing (a packing or tiled file) or /final (a run file).
template <class T> std::vector<T> read(hid_t file, const char* name, hid_t type) {
  hid_t set = H5Dopen2(file, (std::string("/packing/") + name).c_str(), H5P_DEFAULT);
  if (set < 0) set = H5Dopen2(file, (std::string("/final/") + name).c_str(), H5P_DEFAULT);
  if (set < 0) {
    std::fprintf(stderr, "gather_layout: no /packing/%s or /final/%s\n", name, name);
    std::exit(2);
  }
  const hid_t space = H5Dget_space(set);
  std::vector<T> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(set);
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: gather_layout START_FILE [passes]\n");
    return 2;
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(argv[1], H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) {
    std::fprintf(stderr, "gather_layout: cannot open %s\n", argv[1]);
    return 2;
  }
  const auto pij = read<std::int32_t>(file, "pairs", H5T_NATIVE_INT32);
  const auto pos = read<double>(file, "position", H5T_NATIVE_DOUBLE);
  H5Fclose(file);
  const int n = static_cast<int>(pos.size() / 2);
  const long np = static_cast<long>(pij.size() / 2);
  const int passes = argc > 2 ? std::atoi(argv[2]) : std::max(1, static_cast<int>(2e7 / np));
  std::vector<double> x(pos), v(2 * n, 0.01), w(n, 0.1), f(2 * n, 0), tau(n, 0);
  std::vector<Disk> d(n);
  for (int i = 0; i < n; ++i)
    d[i] = {pos[2 * i], pos[2 * i + 1], 0.01, 0.01, 0.1, 0, 0, 0};
  constexpr double cut2 = 1.2 * 1.2;
  // The code's prefetch: 512 pairs ahead, from 1e5 disks (models/disk_model.hpp).
  const long ahead = n >= 100000 ? 512 : np;
  const auto soa = [&] {
    for (long k = 0; k < np; ++k) {
      if (k + ahead < np) {
        const long j = pij[2 * (k + ahead) + 1];
        __builtin_prefetch(&x[2 * j]), __builtin_prefetch(&v[2 * j]), __builtin_prefetch(&w[j]);
        __builtin_prefetch(&f[2 * j], 1), __builtin_prefetch(&tau[j], 1);
      }
      const int i = pij[2 * k], j = pij[2 * k + 1];
      const double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
      const double r2 = dx * dx + dy * dy;
      if (r2 < cut2) {
        const double s =
            (cut2 - r2) * (1 + v[2 * i] - v[2 * j] + v[2 * i + 1] - v[2 * j + 1] + w[i] + w[j]);
        f[2 * i] += s * dx, f[2 * i + 1] += s * dy, f[2 * j] -= s * dx, f[2 * j + 1] -= s * dy;
        tau[i] += s, tau[j] += s;
      }
    }
  };
  const auto aos = [&] {
    for (long k = 0; k < np; ++k) {
      if (k + ahead < np) __builtin_prefetch(&d[pij[2 * (k + ahead) + 1]], 1);
      Disk &a = d[pij[2 * k]], &b = d[pij[2 * k + 1]];
      const double dx = a.x - b.x, dy = a.y - b.y, r2 = dx * dx + dy * dy;
      if (r2 < cut2) {
        const double s = (cut2 - r2) * (1 + a.vx - b.vx + a.vy - b.vy + a.w + b.w);
        a.fx += s * dx, a.fy += s * dy, b.fx -= s * dx, b.fy -= s * dy;
        a.tau += s, b.tau += s;
      }
    }
  };
  std::vector<double> seconds[2];
  for (int round = 0; round < 5; ++round)
    for (int layout = 0; layout < 2; ++layout) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int p = 0; p < passes; ++p)
        layout ? aos() : soa();
      seconds[layout].push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / passes);
    }
  double check = 0;
  for (int i = 0; i < n; ++i)
    check += f[2 * i] + d[i].fx;
  std::printf("N = %d, %ld pairs (%.3g a disk), %d passes a round, checksum %.3g\n", n, np,
              double(np) / n, passes, check);
  for (int layout = 0; layout < 2; ++layout) {
    const double s = median(seconds[layout]);
    std::printf("%s  %.2f ns a pair  %.2f ns a disk\n", layout ? "aos" : "soa", s / np * 1e9,
                s / n * 1e9);
  }
  return 0;
}
