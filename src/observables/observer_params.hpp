#pragma once
// The scene sections of the displacement observers: [pdf] (src/observables/pdf.hpp), [traces]
// (traces.hpp) and [fields] (fields.hpp). Each key is declared beside its observer, in pdf.cpp,
// traces.cpp and fields.cpp, which also hold the readers below.
#include "src/observables/displacement_params.hpp"

#include <cstdint>
#include <vector>

namespace granudiff {

class Reader;

// [pdf]: P(d_x, t), P(d_y, t) of single-disk displacements relative to the centre of mass.
struct PdfParams {
  std::int64_t every = 0;         // sampling interval in steps (0: no /pdf)
  std::vector<std::int64_t> lags; // lag steps, increasing positive multiples of every
};

// [traces]: squared displacements of 50 disks (fewer if N < 50) chosen by run.seed.
struct TracesParams {
  std::int64_t every = 0; // sampling interval in steps (0: no /traces)
};

// [fields]: the displacement field of every disk over intervals from production start.
struct FieldsParams {
  std::vector<std::int64_t> intervals; // steps, each capped at run.steps (empty: no /fields)
};

// Read and validate with the run's length and check interval (the defaults depend on them);
// defaults are recorded. InputError naming the key otherwise.
PdfParams read_pdf(Reader& in, const DisplacementParams& displacement, std::int64_t check_every);
TracesParams read_traces(Reader& in, std::int64_t check_every);
FieldsParams read_fields(Reader& in);

} // namespace granudiff
