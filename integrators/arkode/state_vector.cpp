#include "integrators/arkode/state_vector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace granudiff::arkode {

namespace {

// z = sum_i c_i X_i for serial vectors. SUNDIALS 6.4 ships this as a scalar loop (its arrays
// may alias, and the library is built without alias versioning); it takes more time than the
// force evaluations of a dormand-prince step. This version reads up to four vectors per pass and
// tells the compiler the arrays do not alias; z may only coincide with X[0], as in ARKODE's
// calls (anything else falls back to the library).
int (*library_linear_combination)(int, sunrealtype*, N_Vector*, N_Vector) = nullptr;

int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  for (int i = 1; i < nvec; ++i)
    if (X[i] == z) return library_linear_combination(nvec, c, X, z);
  const sunindextype n = N_VGetLength_Serial(z);
  double* __restrict zd = N_VGetArrayPointer_Serial(z);
  if (X[0] == z) {
    if (c[0] != 1.0)
      for (sunindextype j = 0; j < n; ++j)
        zd[j] *= c[0];
  } else {
    const double* __restrict x = N_VGetArrayPointer_Serial(X[0]);
    for (sunindextype j = 0; j < n; ++j)
      zd[j] = c[0] * x[j];
  }
  int i = 1;
  for (; i + 3 < nvec; i += 4) {
    const double* __restrict a = N_VGetArrayPointer_Serial(X[i]);
    const double* __restrict b = N_VGetArrayPointer_Serial(X[i + 1]);
    const double* __restrict d = N_VGetArrayPointer_Serial(X[i + 2]);
    const double* __restrict e = N_VGetArrayPointer_Serial(X[i + 3]);
    const double ca = c[i], cb = c[i + 1], cd = c[i + 2], ce = c[i + 3];
    for (sunindextype j = 0; j < n; ++j)
      zd[j] += ca * a[j] + cb * b[j] + cd * d[j] + ce * e[j];
  }
  for (; i < nvec; ++i) {
    const double* __restrict a = N_VGetArrayPointer_Serial(X[i]);
    const double ca = c[i];
    for (sunindextype j = 0; j < n; ++j)
      zd[j] += ca * a[j];
  }
  return 0;
}

// sum_j (x_j w_j)^2 with four partial sums (the library's single accumulator does not
// vectorise); ARKODE takes a weighted norm of y_n at every step, even with a fixed step.
sunrealtype weighted_square_sum(N_Vector x, N_Vector w) {
  const sunindextype n = N_VGetLength_Serial(x);
  const double* __restrict xd = N_VGetArrayPointer_Serial(x);
  const double* __restrict wd = N_VGetArrayPointer_Serial(w);
  double s[4] = {0, 0, 0, 0};
  sunindextype j = 0;
  for (; j + 3 < n; j += 4)
    for (int k = 0; k < 4; ++k)
      s[k] += (xd[j + k] * wd[j + k]) * (xd[j + k] * wd[j + k]);
  for (; j < n; ++j)
    s[0] += (xd[j] * wd[j]) * (xd[j] * wd[j]);
  return (s[0] + s[1]) + (s[2] + s[3]);
}
sunrealtype weighted_rms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / N_VGetLength_Serial(x));
}

// z = c x (ARKODE copies y and f several times per step with c = 1).
void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = N_VGetLength_Serial(z);
  const double* xd = N_VGetArrayPointer_Serial(x);
  double* zd = N_VGetArrayPointer_Serial(z);
  if (c == 1.0) {
    if (xd != zd) std::copy(xd, xd + n, zd);
  } else {
    for (sunindextype j = 0; j < n; ++j)
      zd[j] = c * xd[j];
  }
}

} // namespace

Context make_context() {
  SUNContext c = nullptr;
  if (SUNContext_Create(nullptr, &c) != 0 || !c)
    throw std::runtime_error("ARKODE: SUNContext_Create failed");
  return Context(c);
}

void StateVector::wrap(State& s, SUNContext ctx) {
  many_.reset();
  parts_.clear();
  add(s.position.data(), s.position.size(), ctx);
  add(s.velocity.data(), s.velocity.size(), ctx);
  add(s.omega.data(), s.omega.size(), ctx);
  if (!s.history.empty()) add(s.history.data(), static_cast<sunindextype>(s.history.size()), ctx);
  std::array<N_Vector, 4> raw{};
  for (std::size_t k = 0; k < parts_.size(); ++k)
    raw[k] = parts_[k].get();
  many_.reset(N_VNew_ManyVector(static_cast<sunindextype>(parts_.size()), raw.data(), ctx));
  if (!many_) throw std::runtime_error("ARKODE: N_VNew_ManyVector failed");
  if (N_VEnableFusedOps_ManyVector(many_.get(), SUNTRUE) != 0)
    throw std::runtime_error("ARKODE: N_VEnableFusedOps_ManyVector failed");
  wrapped_ = {s.position.data(), s.velocity.data(), s.omega.data(),
              s.history.empty() ? nullptr : s.history.data()};
  lengths_ = {s.position.size(), s.velocity.size(), s.omega.size(),
              static_cast<Eigen::Index>(s.history.size())};
}

bool StateVector::wraps(const State& s) const {
  return many_ && wrapped_[0] == s.position.data() && wrapped_[1] == s.velocity.data() &&
         wrapped_[2] == s.omega.data() &&
         wrapped_[3] == (s.history.empty() ? nullptr : s.history.data()) && same_lengths(s);
}
bool StateVector::same_lengths(const State& s) const {
  return lengths_[0] == s.position.size() && lengths_[1] == s.velocity.size() &&
         lengths_[2] == s.omega.size() &&
         lengths_[3] == static_cast<Eigen::Index>(s.history.size());
}

void StateVector::add(double* data, Eigen::Index n, SUNContext ctx) {
  Vector v(N_VMake_Serial(static_cast<sunindextype>(n), data, ctx));
  if (!v) throw std::runtime_error("ARKODE: N_VMake_Serial failed");
  if (N_VEnableFusedOps_Serial(v.get(), SUNTRUE) != 0)
    throw std::runtime_error("ARKODE: N_VEnableFusedOps_Serial failed");
  library_linear_combination = v->ops->nvlinearcombination; // clones copy the ops
  v->ops->nvlinearcombination = linear_combination;
  v->ops->nvwsqrsumlocal = weighted_square_sum;
  v->ops->nvwrmsnorm = weighted_rms_norm;
  v->ops->nvscale = scale;
  parts_.push_back(std::move(v));
}

void pack(const State& s, std::vector<double>& out) {
  out.clear();
  out.insert(out.end(), s.position.data(), s.position.data() + s.position.size());
  out.insert(out.end(), s.velocity.data(), s.velocity.data() + s.velocity.size());
  out.insert(out.end(), s.omega.data(), s.omega.data() + s.omega.size());
  out.insert(out.end(), s.history.begin(), s.history.end());
}

void unpack(const std::vector<double>& in, State& s) {
  const double* p = in.data();
  std::copy(p, p + s.position.size(), s.position.data());
  p += s.position.size();
  std::copy(p, p + s.velocity.size(), s.velocity.data());
  p += s.velocity.size();
  std::copy(p, p + s.omega.size(), s.omega.data());
  p += s.omega.size();
  std::copy(p, p + s.history.size(), s.history.begin());
}

bool equals_packed(const State& s, const std::vector<double>& packed) {
  const auto same = [](const double* a, const double* b, std::size_t n) {
    return std::equal(a, a + n, b);
  };
  std::size_t at = 0;
  const std::size_t n = s.position.size() + s.velocity.size() + s.omega.size() + s.history.size();
  if (packed.size() != n) return false;
  for (const auto& [data, size] : {std::pair{s.position.data(), std::size_t(s.position.size())},
                                   std::pair{s.velocity.data(), std::size_t(s.velocity.size())},
                                   std::pair{s.omega.data(), std::size_t(s.omega.size())},
                                   std::pair{s.history.data(), s.history.size()}}) {
    if (!same(data, packed.data() + at, size)) return false;
    at += size;
  }
  return true;
}

} // namespace granudiff::arkode
