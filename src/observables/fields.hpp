#pragma once
// Displacement-field observer (group /fields): the displacement of every disk over intervals
// that start at production start t0, of lengths fields.intervals (steps; default 540000 and
// 2000000, the seed's Figs. 1 and 2); intervals longer than the run give one field at the run's
// end instead, /fields/interval_end (attribute capped = 1), so the fields are distinct:
//   /fields/interval_<k>/position [N, 2]      positions at t0, folded into the box [0, Lx) x [0,
//   Ly) /fields/interval_<k>/displacement [N, 2]  r_i(t0 + L) - r_i(t0) - (R(t0 + L) - R(t0)),
//                                             unwrapped, R the mean position (centre of mass)
//   /fields/interval_<k>/species [N]          0 small, 1 large (disks N/2 .. N-1 are large)
//   /fields/interval_<k>/radius [N]
//   attributes interval_steps, interval_time (of that interval); /fields datasets interval_steps
//   [K], interval_time [K].
// The checkpoint holds the positions at t0 and the fields already complete.
#include "src/observables/observer.hpp"

namespace granudiff {

class Reader;

// [fields]: the displacement field of every disk over intervals from production start.
struct FieldsParams {
  std::vector<std::int64_t> intervals; // steps, each capped at run.steps (empty: no /fields)
};

// Reads [fields] (keys declared in fields.cpp).
FieldsParams read_fields(Reader& in);

class FieldsObserver final : public Observer {
public:
  explicit FieldsObserver(const FieldsParams& params) : intervals_(params.intervals) {}
  std::string name() const override { return "fields"; }
  bool wants(std::int64_t step) const override;
  void begin(const ObserverInfo& info, const io::Group* group) override;
  void observe(const Sample& sample) override;
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  void write(const io::Group& group) const override;

private:
  bool beyond_run() const; // some interval is longer than the run

  std::vector<std::int64_t> intervals_; // as given
  std::int64_t first_ = 0, last_ = 0;
  double lx_ = 0, ly_ = 0;
  Eigen::ArrayXd radius_;
  bool has_start_ = false;
  double start_time_ = 0;
  Eigen::Array2Xd start_;
  std::vector<Eigen::Array2Xd> displacement_; // empty until its interval ends
  std::vector<double> interval_time_;
  Eigen::Array2Xd end_; // the field at the run's end, when some interval is longer
  double end_time_ = 0;
};

} // namespace granudiff
