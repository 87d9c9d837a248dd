#include "src/observables/fields.hpp"

#include "src/core/box.hpp"
#include "src/core/errors.hpp"
#include "src/io/file_schema.hpp"
#include "src/scene/observer_params.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <cmath>

namespace granudiff {

namespace {

const Key kFieldsIntervals{"fields.intervals",
                           {540000.0, 2000000.0},
                           "lengths in steps of the displacement fields from production start; "
                           "those longer than the run give one field at its end ([]: no /fields)"};

const ObserverSection kSection{
    "fields", "displacement fields from production start (run only)",
    [](Reader& in, const ObserverContext&) -> std::any { return read_fields(in); }};

// The description of /fields (src/io/file_schema.hpp).
const FileSchemaEntries kSchema{[](const FileSchemaEntries::Add& add) {
  using namespace schema_units;
  add("/parameters/fields.intervals", "steps", "scene key fields.intervals: the field intervals");
  add("/fields", kGroup,
      "displacement fields over each interval of fields.intervals from production start that "
      "the run reached, and interval_end when an interval is longer than the run");
  add("/fields/interval_steps", "steps", "[K] length of each field's interval");
  add("/fields/interval_time", "time", "[K] interval_steps x integrator.dt");
  add("/fields/interval_end", "interval_steps: steps; interval_time: time; capped: 0 or 1",
      "the field from production start to the run's end (capped = 1): some interval is longer "
      "than the run");
  add("/fields/interval_<k>", "interval_steps: steps; interval_time: time; capped: 0 or 1",
      "the field over interval k of fields.intervals from production start");
  add("/fields/interval_<k>/position", "length",
      "[N, 2] positions at the start, folded into the box");
  add("/fields/interval_<k>/displacement", "length",
      "[N, 2] displacements over the interval, unwrapped, centre of mass removed");
  add("/fields/interval_<k>/species", "1", "[N] 0 small, 1 large");
  add("/fields/interval_<k>/radius", "length", "[N] radii");
}};

} // namespace

FieldsParams read_fields(Reader& in) {
  FieldsParams p;
  for (double l : in.array(kFieldsIntervals)) {
    if (!(l > 0 && l == std::floor(l) && l < 9e18))
      throw InputError(kFieldsIntervals.name(), in.shown(kFieldsIntervals),
                       "must be positive integers (steps)");
    p.intervals.push_back(std::int64_t(l));
  }
  return p;
}

bool FieldsObserver::wants(std::int64_t step) const {
  if (step == first_ || (step == last_ && beyond_run())) return true;
  return std::find(intervals_.begin(), intervals_.end(), step - first_) != intervals_.end();
}

bool FieldsObserver::beyond_run() const {
  for (std::int64_t l : intervals_)
    if (l > last_ - first_) return true;
  return false;
}

void FieldsObserver::begin(const ObserverInfo& info, const io::Group*) {
  first_ = info.first_step;
  last_ = info.last_step;
  lx_ = info.model.box().lx;
  ly_ = info.model.box().ly;
  radius_ = info.model.particles().radius;
  displacement_.resize(intervals_.size());
  interval_time_.resize(intervals_.size(), 0.0);
}

void FieldsObserver::observe(const Sample& s) {
  const Eigen::Array2Xd& r = s.state.position;
  if (!has_start_) {
    start_ = r;
    start_time_ = s.state.time;
    has_start_ = true;
  }
  if (s.state.step == last_ && beyond_run()) {
    end_ = r - start_;
    const Eigen::Array2d com = end_.rowwise().mean();
    end_.colwise() -= com;
    end_time_ = s.state.time - start_time_;
  }
  for (std::size_t k = 0; k < intervals_.size(); ++k) {
    if (s.state.step - first_ != intervals_[k] || displacement_[k].size() > 0) continue;
    Eigen::Array2Xd d = r - start_;
    const Eigen::Array2d com = d.rowwise().mean();
    d.colwise() -= com;
    displacement_[k] = std::move(d);
    interval_time_[k] = s.state.time - start_time_;
  }
}

void FieldsObserver::save(Archive& out) const {
  out.put_int("has_start", has_start_ ? 1 : 0);
  if (!has_start_) return;
  out.put_array("start", start_);
  out.put_real("start_time", start_time_);
  for (std::size_t k = 0; k < displacement_.size(); ++k)
    if (displacement_[k].size() > 0) {
      out.put_array("displacement" + std::to_string(k), displacement_[k]);
      out.put_real("interval_time" + std::to_string(k), interval_time_[k]);
    }
  if (end_.size() > 0) {
    out.put_array("end", end_);
    out.put_real("end_time", end_time_);
  }
}

void FieldsObserver::load(const Archive& in) {
  has_start_ = in.get_int("has_start") != 0;
  if (!has_start_) return;
  in.get_array("start", start_, 2);
  start_time_ = in.get_real("start_time");
  displacement_.assign(intervals_.size(), {});
  interval_time_.assign(intervals_.size(), 0.0);
  for (std::size_t k = 0; k < intervals_.size(); ++k)
    if (in.has("displacement" + std::to_string(k))) {
      in.get_array("displacement" + std::to_string(k), displacement_[k], 2);
      interval_time_[k] = in.get_real("interval_time" + std::to_string(k));
    }
  if (in.has("end")) {
    in.get_array("end", end_, 2);
    end_time_ = in.get_real("end_time");
  }
}

void FieldsObserver::write(const io::Group& g) const {
  const int n = int(radius_.size());
  const hsize_t hn = hsize_t(n);
  std::vector<long long> steps, species(n);
  std::vector<double> times, radius(radius_.data(), radius_.data() + n), folded(2 * n);
  for (int i = 0; i < n; ++i)
    species[i] = i < n / 2 ? 0 : 1;
  if (has_start_)
    for (int i = 0; i < n; ++i) {
      folded[2 * i] = wrap(start_(0, i), lx_);
      folded[2 * i + 1] = wrap(start_(1, i), ly_);
    }
  const auto field = [&](const std::string& name, std::int64_t length, double time,
                         const Eigen::Array2Xd& d, bool capped) {
    steps.push_back(length);
    times.push_back(time);
    const io::Group sub = g.group(name);
    sub.dataset("position", folded, {hn, 2});
    sub.dataset("displacement", std::vector<double>(d.data(), d.data() + d.size()), {hn, 2});
    sub.dataset("species", species);
    sub.dataset("radius", radius);
    sub.attribute("interval_steps", (long long)length);
    sub.attribute("interval_time", time);
    sub.attribute("capped", (long long)capped);
  };
  for (std::size_t k = 0; k < intervals_.size(); ++k)
    if (displacement_[k].size() > 0)
      field("interval_" + std::to_string(k), intervals_[k], interval_time_[k], displacement_[k],
            false);
  // One field at the run's end for the intervals it did not reach.
  if (beyond_run() && end_.size() > 0) field("interval_end", last_ - first_, end_time_, end_, true);
  g.dataset("interval_steps", steps);
  g.dataset("interval_time", times);
}

} // namespace granudiff
