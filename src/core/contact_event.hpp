#pragma once
// A non-smooth point of the contact law that a stepper located in time (the ARKODE stepper's
// root finding in two-disk scenes), as the collision observer receives it.

namespace granudiff {

struct ContactEvent {
  enum Kind { onset, release } kind;
  double time;
  int i, j; // the pair
};

} // namespace granudiff
