#include <wetbed/kernel/particles.hpp>

#include <numbers>

namespace wetbed {

namespace {
template <class T>
void permute(std::vector<T> &v, const std::vector<std::uint32_t> &order, std::vector<T> &tmp) {
  tmp.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
  v.swap(tmp);
}
}  // namespace

void ParticleStore::resize(std::size_t n) {
  for (auto *c : {&x,  &y,  &z,  &vx, &vy, &vz,     &wx,   &wy,       &wz,      &fx,
                  &fy, &fz, &tx, &ty, &tz, &radius, &mass, &inv_mass, &inertia, &inv_inertia})
    c->resize(n, 0.0);
  id.resize(n, 0);
  set.resize(n, 0);
  if (has_liquid) liquid.resize(n, 0.0);
}

void ParticleStore::add(double px, double py, double pz, double r, double density, std::uint64_t pid,
                        std::int32_t pset) {
  const std::size_t k = size();
  resize(k + 1);
  x[k] = px;
  y[k] = py;
  z[k] = pz;
  radius[k] = r;
  // solid sphere: m = rho 4/3 pi r^3, I = 2/5 m r^2
  mass[k] = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  inv_mass[k] = 1.0 / mass[k];
  inertia[k] = 0.4 * mass[k] * r * r;
  inv_inertia[k] = 1.0 / inertia[k];
  id[k] = pid;
  set[k] = pset;
}

void ParticleStore::reorder(const std::vector<std::uint32_t> &order) {
  std::vector<double> tmp;
  for (auto *c : {&x,  &y,  &z,  &vx, &vy, &vz,     &wx,   &wy,       &wz,      &fx,
                  &fy, &fz, &tx, &ty, &tz, &radius, &mass, &inv_mass, &inertia, &inv_inertia})
    permute(*c, order, tmp);
  std::vector<std::uint64_t> tid;
  permute(id, order, tid);
  std::vector<std::int32_t> tset;
  permute(set, order, tset);
  if (has_liquid) permute(liquid, order, tmp);
}

}  // namespace wetbed
