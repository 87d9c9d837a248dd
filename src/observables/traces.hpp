#pragma once
// Traces observer (group /traces): the squared displacement of single disks against time, for
// K = min(50, N) disks chosen at random by run.seed (Philox stream Stream::traces, a partial
// Fisher-Yates shuffle; listed in increasing index), sampled every E = traces.every steps from
// the production start t0 (first + j E, the first sample being t0 itself):
//   d2[f, k]     = |r_i(t) - r_i(t0) - (R(t) - R(t0))|^2, R the mean position of all disks;
//   d2_raw[f, k] = |r_i(t) - r_i(t0)|^2 (positions unwrapped).
// Streamed to the file like the trajectory: time [F], step [F], d2 [F, K], d2_raw [F, K]; disk
// [K] (indices) is written at the end. The checkpoint holds the positions at t0 (the series are
// in the checkpoint's copy of the output), so a resumed run appends exactly what the
// uninterrupted one would. Without a file it keeps nothing.
#include "src/observables/observer.hpp"

#include <optional>

namespace granudiff {

// The K = min(count, n) disks of the traces, from (seed, Stream::traces), increasing.
std::vector<int> choose_trace_disks(std::uint64_t seed, int n, int count = 50);

class Reader;

// [traces]: squared displacements of 50 disks (fewer if N < 50) chosen by run.seed.
struct TracesParams {
  std::int64_t every = 0; // sampling interval in steps (0: no /traces)
};

// Reads [traces] (keys declared in traces.cpp); traces.every defaults to run.check_every.
TracesParams read_traces(Reader& in, std::int64_t check_every);

class TracesObserver final : public Observer {
public:
  explicit TracesObserver(const TracesParams& params) : every_(params.every) {}
  std::string name() const override { return "traces"; }
  bool wants(std::int64_t step) const override {
    return step >= first_ && (step - first_) % every_ == 0;
  }
  void begin(const ObserverInfo& info, const io::Group* group) override;
  void observe(const Sample& sample) override;
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  void write(const io::Group& group) const override;

private:
  std::int64_t every_;
  std::int64_t first_ = 0;
  std::vector<int> disks_;
  bool has_origin_ = false;
  Eigen::Array2Xd origin_;    // positions of the traced disks at t0
  Eigen::Array2d com_origin_; // mean position of all disks at t0
  std::optional<io::Series> time_, step_, d2_, d2_raw_;
};

} // namespace granudiff
