#pragma once
// The description of every group and dataset of the output files (run, packing, jam; README
// "Output"): one table of object paths -> `units` and a one-line `description`, the reference for
// what each object holds. OutputFile::finish() applies it (describe_objects) to every file it
// completes, so the writers only write data.
//
// Paths: "/" is the root, "/pdf/x" a dataset. A component may hold one placeholder "<name>",
// which matches one or more characters other than '/' ("/fields/interval_<k>",
// "/jam/seed_<s>"); an entry without placeholders takes precedence over a pattern, and among
// patterns the first in the table wins.
//
// Units are in the scene's units (README "The model"): length = the small-disk diameter, mass =
// the disk mass m, time = the unit of integrator.dt (in which Kn, gamma_n, gamma and Gamma are
// given). Words used: "1" (dimensionless), "count", "steps" (steps of integrator.dt, or an
// absolute step), "index" (a disk index, 0-based), "text". A dataset's `units` are those of its
// values; a group's `units` give the units of its attributes, "name: unit; ..." ("n/a" when it
// has none with a unit).
#include <hdf5.h>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace granudiff {

struct ObjectSchema {
  std::string path;
  std::string units;
  std::string description;
};

// Units of recurring quantities (README "The model"; 2D: pressure is force per length).
namespace schema_units {
inline constexpr const char* kEnergy = "mass length^2/time^2";
inline constexpr const char* kPressure = "mass/time^2";
inline constexpr const char* kForce = "mass length/time^2";
// P / Kn: Kn in force/length^(3/2) for the Hertz law, force/length for Hooke (contact.normal).
inline constexpr const char* kReducedPressure =
    "length^(1/2) (hertz; 1 with contact.normal = hooke)";
inline constexpr const char* kKick = "mass^2 length^2/time^3"; // Gamma: impulse sqrt(Gamma dt)
inline constexpr const char* kGroup = "n/a (no attributes with a unit; units on each dataset)";
} // namespace schema_units

// Entries described beside the code that writes their objects (an observer's group, in the
// observer's .cpp), declared at namespace scope: `describe` adds them when the table is first
// built, after the table's own entries (so they come after its patterns).
class FileSchemaEntries {
public:
  using Add = std::function<void(std::string path, std::string units, std::string description)>;
  using Describe = void (*)(const Add& add);
  explicit FileSchemaEntries(Describe describe);
};

// The table, in the order of README "Output".
const std::vector<ObjectSchema>& file_schema();

// The entry describing an object path, or nullptr when the table has none.
const ObjectSchema* find_schema(std::string_view path);

// Whether `path` matches `pattern` (placeholders as above).
bool schema_matches(std::string_view pattern, std::string_view path);

// Writes `units` and `description` from the table on every group and dataset of an open file,
// replacing attributes of those names. Objects without an entry get units "" and a description
// saying so (never silently skipped); their paths are returned.
std::vector<std::string> describe_objects(hid_t file);

} // namespace granudiff
