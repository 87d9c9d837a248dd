#include "models/make_model.hpp"

#include "models/damping_linear.hpp"
#include "models/disk_model.hpp"
#include "models/normal_hertz.hpp"
#include "models/tangential_mindlin.hpp"

namespace granudiff {

namespace {

struct Parts {
  Particles particles;
  Box box;
  std::optional<Agitation> agitation;
  std::optional<NeighbourList> list;
};

template <class Damping, class Tangential>
std::unique_ptr<Model> with_periodicity(Parts parts, Damping damping, Tangential tangential,
                                        double kn) {
  using Law = ContactLaw<HertzNormal, Damping, Tangential>;
  Law law{HertzNormal{kn}, damping, tangential};
  if (parts.box.periodic)
    return std::make_unique<DiskModel<Law, true>>(std::move(parts.particles), parts.box,
                                                  parts.agitation, law, std::move(parts.list));
  return std::make_unique<DiskModel<Law, false>>(std::move(parts.particles), parts.box,
                                                 parts.agitation, law, std::move(parts.list));
}

template <class Damping>
std::unique_ptr<Model> with_friction(const ModelParams& s, Parts parts, Damping damping) {
  if (s.frictional())
    return with_periodicity(std::move(parts), damping, MindlinCoulomb{s.kt, s.mu}, s.kn);
  return with_periodicity(std::move(parts), damping, Frictionless{}, s.kn);
}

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
  if (s.gamma_n > 0) return with_friction(s, std::move(parts), LinearDamping{s.gamma_n});
  return with_friction(s, std::move(parts), NoDamping{});
}

} // namespace granudiff
