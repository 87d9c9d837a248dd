#include "src/observables/traces.hpp"

#include "src/core/rng.hpp"
#include "src/io/file_schema.hpp"
#include "src/scene/observer_params.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <numeric>

namespace granudiff {

namespace {

const Key kTracesEvery{"traces.every", derived("run.check_every"),
                       "sampling interval of the 50 single-disk traces in steps, >= 0 (0: no "
                       "/traces)"};

const ObserverSection kSection{"traces", "squared displacements of 50 single disks (run only)",
                               [](Reader& in, const ObserverContext& c) -> std::any {
                                 return read_traces(in, c.check_every);
                               }};

// The description of /traces (src/io/file_schema.hpp).
const FileSchemaEntries kSchema{[](const FileSchemaEntries::Add& add) {
  using namespace schema_units;
  add("/traces", "every: steps",
      "squared displacements of K = min(50, N) disks chosen by run.seed, every traces.every "
      "steps from production start t0");
  add("/traces/disk", "index", "[K] the disks traced");
  add("/traces/time", "time", "[F] simulated time of each record");
  add("/traces/step", "steps", "[F] absolute step of each record");
  add("/traces/d2", "length^2", "[F, K] |r_i(t) - r_i(t0) - (R(t) - R(t0))|^2, R centre of mass");
  add("/traces/d2_raw", "length^2", "[F, K] |r_i(t) - r_i(t0)|^2");
}};

} // namespace

TracesParams read_traces(Reader& in, std::int64_t check_every) {
  TracesParams p;
  p.every = in.integer(kTracesEvery, check_every);
  in.require(p.every >= 0, kTracesEvery, double(p.every), "must be >= 0 (0: no /traces)");
  return p;
}

std::vector<int> choose_trace_disks(std::uint64_t seed, int n, int count) {
  const CounterRng rng(seed, Stream::traces);
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  const int k = std::min(count, n);
  for (int j = 0; j < k; ++j) {
    const double u = rng.uniform2(std::uint64_t(j), 0)[0]; // in (0, 1)
    const int pick = j + std::min(n - j - 1, int(u * (n - j)));
    std::swap(all[j], all[pick]);
  }
  std::vector<int> out(all.begin(), all.begin() + k);
  std::sort(out.begin(), out.end());
  return out;
}

void TracesObserver::begin(const ObserverInfo& info, const io::Group* group) {
  first_ = info.first_step;
  disks_ = choose_trace_disks(info.seed, info.model.particles().size());
  if (!group) return;
  const hsize_t k = disks_.size();
  time_.emplace(group->series("time", {}));
  step_.emplace(group->count_series("step", {}));
  d2_.emplace(group->series("d2", {k}));
  d2_raw_.emplace(group->series("d2_raw", {k}));
}

void TracesObserver::observe(const Sample& s) {
  const Eigen::Array2Xd& r = s.state.position;
  const Eigen::Array2d com = r.rowwise().mean();
  if (!has_origin_) {
    origin_.resize(2, Eigen::Index(disks_.size()));
    for (std::size_t k = 0; k < disks_.size(); ++k)
      origin_.col(Eigen::Index(k)) = r.col(disks_[k]);
    com_origin_ = com;
    has_origin_ = true;
  }
  if (!time_) return;
  std::vector<double> d2(disks_.size()), raw(disks_.size());
  for (std::size_t k = 0; k < disks_.size(); ++k) {
    const Eigen::Array2d d = r.col(disks_[k]) - origin_.col(Eigen::Index(k));
    raw[k] = d.square().sum();
    d2[k] = (d - (com - com_origin_)).square().sum();
  }
  const std::int64_t step = s.state.step;
  time_->append(&s.state.time);
  step_->append(&step);
  d2_->append(d2.data());
  d2_raw_->append(raw.data());
}

void TracesObserver::save(Archive& out) const {
  out.put_int("has_origin", has_origin_ ? 1 : 0);
  if (!has_origin_) return;
  out.put_array("origin", origin_);
  out.put_array("com_origin", com_origin_);
}

void TracesObserver::load(const Archive& in) {
  has_origin_ = in.get_int("has_origin") != 0;
  if (!has_origin_) return;
  in.get_array("origin", origin_, 2);
  std::vector<double> c = in.get_reals("com_origin");
  com_origin_ = Eigen::Array2d(c.at(0), c.at(1));
}

void TracesObserver::write(const io::Group& g) const {
  g.dataset("disk", std::vector<long long>(disks_.begin(), disks_.end()));
  g.attribute("every", (long long)every_);
}

} // namespace granudiff
