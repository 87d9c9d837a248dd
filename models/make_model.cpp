#include "models/make_model.hpp"

#include "models/damping_linear.hpp"
#include "models/disk_model.hpp"
#include "models/normal_hertz.hpp"
#include "models/normal_hooke.hpp"
#include "models/tangential_mindlin.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace granudiff {

namespace {

struct Parts {
  Particles particles;
  Box box;
  std::optional<Agitation> agitation;
  std::optional<NeighbourList> list;
};

template <class Normal, class Damping, class Tangential>
std::unique_ptr<Model> with_periodicity(Parts parts, Normal normal, Damping damping,
                                        Tangential tangential) {
  using Law = ContactLaw<Normal, Damping, Tangential>;
  Law law{normal, damping, tangential};
  if (parts.box.periodic)
    return std::make_unique<DiskModel<Law, true>>(std::move(parts.particles), parts.box,
                                                  parts.agitation, law, std::move(parts.list));
  return std::make_unique<DiskModel<Law, false>>(std::move(parts.particles), parts.box,
                                                 parts.agitation, law, std::move(parts.list));
}

template <class Normal, class Damping>
std::unique_ptr<Model> with_friction(const ModelParams& s, Parts parts, Normal normal,
                                     Damping damping) {
  if (s.frictional())
    return with_periodicity(std::move(parts), normal, damping, MindlinCoulomb{s.kt, s.mu});
  return with_periodicity(std::move(parts), normal, damping, Frictionless{});
}

template <class Normal> std::unique_ptr<Model> with_normal(const ModelParams& s, Parts parts) {
  const Normal normal{s.kn};
  if (s.gamma_n > 0) return with_friction(s, std::move(parts), normal, LinearDamping{s.gamma_n});
  return with_friction(s, std::move(parts), normal, NoDamping{});
}

// One row per normal law of contact.normal: its name and its model (the law's header, built
// from contact.kn; README "The model").
struct NormalLawRow {
  const char* name;
  std::unique_ptr<Model> (*make)(const ModelParams&, Parts);
};
const NormalLawRow kNormalLaws[] = {
    {"hertz", with_normal<HertzNormal>},
    {"hooke", with_normal<HookeNormal>},
};

std::vector<std::string> law_names() {
  std::vector<std::string> out;
  for (const NormalLawRow& row : kNormalLaws)
    out.push_back(row.name);
  return out;
}
// What contact.normal accepts (src/scene/model_params.hpp).
const NormalLaws kRegister{law_names()};

} // namespace

std::unique_ptr<Model> make_model(const ModelParams& s, const Box& box, bool agitated) {
  Parts parts;
  parts.particles = Particles::binary(s.n, s.r_small, s.r_large, s.mass);
  parts.box = box;
  if (s.agitation && agitated)
    parts.agitation =
        Agitation{s.agitation->gamma, s.agitation->Gamma, s.seed,
                  s.agitation->noise == "gaussian" ? Noise::gaussian : Noise::uniform};
  if (s.n > 2) parts.list.emplace(parts.box, parts.particles.radius, s.skin);
  for (const NormalLawRow& row : kNormalLaws)
    if (s.normal == row.name) return row.make(s, std::move(parts));
  throw std::logic_error("make_model: no normal law " + s.normal); // the scene checked it
}

} // namespace granudiff
