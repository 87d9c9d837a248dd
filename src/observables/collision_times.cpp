#include "src/observables/collision_times.hpp"

#include "src/io/file_schema.hpp"

namespace granudiff {

namespace {

// The description of /collision (src/io/file_schema.hpp).
const FileSchemaEntries kSchema{[](const FileSchemaEntries::Add& add) {
  using namespace schema_units;
  add("/collision", "count: count; t_start, t_end: time",
      "contact events located by the stepper (two disks): onsets, the first onset, the first "
      "release after it");
}};

} // namespace

void CollisionObserver::observe(const Sample& s) {
  for (const ContactEvent& e : s.events) {
    if (e.kind == ContactEvent::onset) {
      if (count_ == 0) t_start_ = e.time;
      ++count_;
    } else if (count_ == 1 && std::isnan(t_end_)) {
      t_end_ = e.time;
    }
  }
}

void CollisionObserver::save(Archive& out) const {
  out.put_int("count", count_);
  out.put_real("t_start", t_start_);
  out.put_real("t_end", t_end_);
}

void CollisionObserver::load(const Archive& in) {
  count_ = in.get_int("count");
  t_start_ = in.get_real("t_start");
  t_end_ = in.get_real("t_end");
}

void CollisionObserver::write(const io::Group& g) const {
  if (count_ == 0) return;
  g.attribute("count", (long long)count_);
  g.attribute("t_start", t_start_);
  if (!std::isnan(t_end_)) g.attribute("t_end", t_end_);
}

} // namespace granudiff
