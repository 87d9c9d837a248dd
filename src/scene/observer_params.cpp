#include "src/scene/observer_params.hpp"

#include "src/core/errors.hpp"
#include "src/core/lag_grid.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace granudiff {

namespace {

const Key kObservers{"run.observers", std::vector<std::string>{"thermo"},
                     "the observers of production, each at most once: thermo, pdf, traces, "
                     "fields, displacement ([]: none; README \"Observers\")"};

const Key kEvery{"displacement.every", derived("run.check_every"),
                 "sample positions for the displacement moments every k steps, >= 0 (0: none)"};
const Key kPointsPerDecade{"displacement.points_per_decade", 8,
                           "lags per decade of the displacement moments, 1 to 20"};
const Key kFitWindow{"displacement.fit_window",
                     derived("[] (the decade of lags ending at the longest lag <= run / 16)"),
                     "[t0, t1]: the lags of the D line fit, 0 < t0 < t1 in time units; t1 also "
                     "ends the crossover fit"};
const Key kDiffusiveTolerance{"displacement.diffusive_tolerance", 0.05,
                              "not_diffusive when the log slope of <d^2> over the fit window "
                              "differs from 1 by more than max(this, 2 errors); 0 to 1"};

const Key kPdfEvery{"pdf.every", derived("run.check_every"),
                    "sampling interval of the displacement PDFs in steps, >= 0 (0: no /pdf)"};
const Key kPdfLags{"pdf.lags",
                   derived("the half-decade points of the /displacement lag grid from 10 "
                           "samples on, multiples of pdf.every"),
                   "lags in steps: increasing positive multiples of pdf.every (a lag longer than "
                   "the run is written once a run reaches it)"};

// The default lags: the points 0, ppd / 2, ppd, 3 ppd / 2, ... of the /displacement lag grid
// (DisplacementCorrelator::lag_grid) from 10 samples of displacement.every on, in steps, that
// are multiples of pdf.every, up to 1e10 steps: independent of run.steps, so that a run extended
// to a longer length has the lags of the longer run (README "Extending a run").
std::vector<double> default_lags(const DisplacementParams& d, std::int64_t every) {
  const std::int64_t unit = d.every > 0 ? d.every : every;
  std::vector<double> out;
  for (int m = 2;; ++m) {
    const int i = int(std::lround(m * d.points_per_decade / 2.0));
    const std::int64_t samples = lag_grid_point(i, d.points_per_decade);
    const double lag = double(samples) * double(unit);
    if (lag > 1e10) return out;
    if (samples >= 10 && std::int64_t(lag) % every == 0 && (out.empty() || lag > out.back()))
      out.push_back(lag);
  }
}

const Key kTracesEvery{"traces.every", derived("run.check_every"),
                       "sampling interval of the 50 single-disk traces in steps, >= 0 (0: no "
                       "/traces)"};

const Key kFieldsIntervals{"fields.intervals",
                           {540000.0, 2000000.0},
                           "lengths in steps of the displacement fields from production start; "
                           "those longer than the run give one field at its end ([]: no /fields)"};

} // namespace

const std::vector<std::string>& observer_names() {
  static const std::vector<std::string> names{"thermo", "pdf", "traces", "fields", "displacement"};
  return names;
}

std::vector<std::string> read_observers(Reader& in) {
  const std::vector<std::string> listed = in.strings(kObservers);
  std::string allowed;
  for (const std::string& n : observer_names())
    allowed += (allowed.empty() ? "" : ", ") + n;
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const auto& names = observer_names();
    if (std::find(names.begin(), names.end(), listed[k]) == names.end())
      throw InputError(kObservers.name(), in.shown(kObservers),
                       "\"" + listed[k] + "\" is no observer: the names are " + allowed);
    if (std::find(listed.begin(), listed.begin() + k, listed[k]) != listed.begin() + k)
      throw InputError(kObservers.name(), in.shown(kObservers),
                       "lists \"" + listed[k] + "\" twice: each of " + allowed + " at most once");
  }
  return listed;
}

DisplacementParams read_displacement(Reader& in, std::int64_t check_every) {
  DisplacementParams p;
  p.every = in.integer(kEvery, check_every);
  in.require(p.every >= 0, kEvery, double(p.every), "must be >= 0 steps (0: no observer)");
  p.points_per_decade = static_cast<int>(in.integer(kPointsPerDecade));
  in.require(p.points_per_decade >= 1 && p.points_per_decade <= 20, kPointsPerDecade,
             p.points_per_decade, "must be 1 to 20");
  const std::vector<double> window = in.array(kFitWindow, std::vector<double>{});
  if (!window.empty()) {
    const bool ok =
        window.size() == 2 && window[0] > 0 && window[1] > window[0] && std::isfinite(window[1]);
    if (!ok)
      throw InputError(kFitWindow.name(), in.shown(kFitWindow),
                       "must be [] or [t0, t1] with 0 < t0 < t1 (time units)");
    p.fit.window_t0 = window[0];
    p.fit.window_t1 = window[1];
  }
  p.fit.tolerance = in.number(kDiffusiveTolerance);
  in.require(p.fit.tolerance >= 0 && p.fit.tolerance < 1, kDiffusiveTolerance, p.fit.tolerance,
             "must be >= 0 and < 1");
  return p;
}

PdfParams read_pdf(Reader& in, const DisplacementParams& displacement, std::int64_t check_every) {
  PdfParams p;
  p.every = in.integer(kPdfEvery, check_every);
  in.require(p.every >= 0, kPdfEvery, double(p.every), "must be >= 0 (0: no /pdf)");
  if (p.every == 0) return p;
  const std::vector<double> lags = in.array(kPdfLags, default_lags(displacement, p.every));
  for (double l : lags) {
    const std::string allowed =
        "must be increasing multiples of pdf.every = " + std::to_string(p.every);
    if (!(l > 0 && l == std::floor(l) && l < 9e18) || std::int64_t(l) % p.every != 0 ||
        (!p.lags.empty() && std::int64_t(l) <= p.lags.back()))
      throw InputError(kPdfLags.name(), in.shown(kPdfLags), allowed);
    p.lags.push_back(std::int64_t(l));
  }
  return p;
}

TracesParams read_traces(Reader& in, std::int64_t check_every) {
  TracesParams p;
  p.every = in.integer(kTracesEvery, check_every);
  in.require(p.every >= 0, kTracesEvery, double(p.every), "must be >= 0 (0: no /traces)");
  return p;
}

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

} // namespace granudiff
