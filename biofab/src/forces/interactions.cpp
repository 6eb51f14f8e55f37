// Interactions between spheroids (thesis 4.1, 5.1.2, 6.1): Lennard-Jones (eq. 4.1), the
// pull toward the other spheroids' centres of mass, adhesion links made on contact, and
// elastic collisions (eq. 4.4). Each is a gather over the per-step pair table.
#include "forces/interactions_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace biofab::detail {

namespace {

double raw_potential(const LennardJones& parameters, double r) {
  const double ratio6 = std::pow(parameters.sigma / r, 6);
  return 4.0 * parameters.epsilon * (ratio6 * ratio6 - ratio6);
}

double raw_derivative(const LennardJones& parameters, double r) {
  const double ratio6 = std::pow(parameters.sigma / r, 6);
  return 24.0 * parameters.epsilon / r * (ratio6 - 2.0 * ratio6 * ratio6);
}

}  // namespace

double lennard_jones_potential(const LennardJones& parameters, double r) {
  if (r >= parameters.cutoff) return 0.0;
  const double shift = raw_potential(parameters, parameters.cutoff);
  const double cap = lennard_jones_cap_ratio * parameters.sigma;
  if (r < cap) {
    return raw_potential(parameters, cap) + raw_derivative(parameters, cap) * (r - cap) - shift;
  }
  return raw_potential(parameters, r) - shift;
}

double lennard_jones_derivative(const LennardJones& parameters, double r) {
  if (r >= parameters.cutoff) return 0.0;
  return raw_derivative(parameters, std::max(r, lennard_jones_cap_ratio * parameters.sigma));
}

double add_lennard_jones(const LennardJones& parameters, const ParticleSystem& particles,
                         const Vectors& positions, const NeighbourTable& pairs, int threads,
                         Vectors* forces, bool want_energy) {
  const std::size_t count = particles.size();
  std::vector<double> energies(want_energy ? count : 0, 0.0);
  const auto n = static_cast<std::int64_t>(count);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    double energy = 0.0;
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      if (particles.spheroid[j] == particles.spheroid[i]) continue;
      const Eigen::Vector3d offset = positions[i] - positions[j];
      const double r = offset.norm();
      if (r >= parameters.cutoff) continue;
      if (want_energy) energy += 0.5 * lennard_jones_potential(parameters, r);
      // Coincident particles have no direction to push along; the cap bounds the rest.
      if (r > 0.0) force -= (lennard_jones_derivative(parameters, r) / r) * offset;
    }
    if (forces != nullptr) (*forces)[i] += force;
    if (want_energy) energies[i] = energy;
  }
  double total = 0.0;
  for (double e : energies) total += e;
  return total;
}

void AdhesionLinks::update(const Adhesion& parameters, const ParticleSystem& particles,
                           const NeighbourTable& pairs) {
  const Vectors& x = particles.positions;
  bool changed = false;
  // Creep and break existing links.
  std::vector<Link> kept;
  kept.reserve(links_.size());
  for (Link link : links_) {
    const double r = (x[link.first] - x[link.second]).norm();
    if (r == 0.0) {  // coincident: no strain to creep toward; the rest length stays > 0
      kept.push_back(link);
      continue;
    }
    const double strain = (r - link.rest_length) / link.rest_length;
    if (std::abs(strain) > parameters.break_strain) {
      changed = true;
      continue;
    }
    if (strain > parameters.yield_strain) link.rest_length = r / (1.0 + parameters.yield_strain);
    if (strain < -parameters.yield_strain) link.rest_length = r / (1.0 - parameters.yield_strain);
    kept.push_back(link);
  }
  // New contacts, in increasing (first, second) order.
  std::vector<Link> created;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      if (j <= i || particles.spheroid[j] == particles.spheroid[i]) continue;
      const double r = (x[i] - x[j]).norm();
      if (r >= parameters.contact_distance || r <= 0.0) continue;
      const Link candidate{static_cast<Index>(i), j, r};
      const auto less = [](const Link& a, const Link& b) {
        return a.first != b.first ? a.first < b.first : a.second < b.second;
      };
      if (!std::binary_search(kept.begin(), kept.end(), candidate, less)) created.push_back(candidate);
    }
  }
  if (!created.empty()) {
    changed = true;
    std::sort(created.begin(), created.end(), [](const Link& a, const Link& b) {
      return a.first != b.first ? a.first < b.first : a.second < b.second;
    });
    std::vector<Link> merged;
    merged.reserve(kept.size() + created.size());
    std::merge(kept.begin(), kept.end(), created.begin(), created.end(), std::back_inserter(merged),
               [](const Link& a, const Link& b) {
                 return a.first != b.first ? a.first < b.first : a.second < b.second;
               });
    kept.swap(merged);
  }
  links_.swap(kept);
  if (changed || by_particle_.offsets.size() != particles.size() + 1) rebuild_table(particles.size());
}

void AdhesionLinks::rebuild_table(std::size_t particle_count) {
  by_particle_.offsets.assign(particle_count + 1, 0);
  for (const Link& link : links_) {
    ++by_particle_.offsets[link.first + 1];
    ++by_particle_.offsets[link.second + 1];
  }
  for (std::size_t i = 0; i < particle_count; ++i) by_particle_.offsets[i + 1] += by_particle_.offsets[i];
  by_particle_.indices.resize(2 * links_.size());
  std::vector<Index> fill(by_particle_.offsets.begin(), by_particle_.offsets.end() - 1);
  for (std::size_t id = 0; id < links_.size(); ++id) {
    by_particle_.indices[fill[links_[id].first]++] = static_cast<Index>(id);
    by_particle_.indices[fill[links_[id].second]++] = static_cast<Index>(id);
  }
}

double AdhesionLinks::add_forces(const Adhesion& parameters, const Vectors& positions, int threads,
                                 Vectors* forces, bool want_energy) const {
  if (forces != nullptr && !links_.empty()) {
    const auto n = static_cast<std::int64_t>(by_particle_.offsets.size() - 1);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t p = 0; p < n; ++p) {
      const auto i = static_cast<std::size_t>(p);
      Eigen::Vector3d force = Eigen::Vector3d::Zero();
      for (Index slot = by_particle_.offsets[i]; slot < by_particle_.offsets[i + 1]; ++slot) {
        const Link& link = links_[by_particle_.indices[slot]];
        const Index other = link.first == i ? link.second : link.first;
        const Eigen::Vector3d offset = positions[i] - positions[other];
        const double r = offset.norm();
        if (r > 0.0) force -= (parameters.stiffness * (r - link.rest_length) / r) * offset;
      }
      (*forces)[i] += force;
    }
  }
  double energy = 0.0;
  if (want_energy) {
    for (const Link& link : links_) {
      const double stretch = (positions[link.first] - positions[link.second]).norm() - link.rest_length;
      energy += 0.5 * parameters.stiffness * stretch * stretch;
    }
  }
  return energy;
}

void add_attraction(const Attraction& parameters, const ParticleSystem& particles, Vectors& forces) {
  const std::size_t spheroids = particles.num_spheroids();
  std::vector<double> mass(spheroids, 0.0), radius(spheroids, 0.0);
  Vectors centre(spheroids, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    mass[particles.spheroid[i]] += particles.masses[i];
    centre[particles.spheroid[i]] += particles.masses[i] * particles.positions[i];
  }
  for (std::size_t s = 0; s < spheroids; ++s) {
    if (mass[s] > 0.0) centre[s] /= mass[s];
  }
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const std::uint32_t s = particles.spheroid[i];
    radius[s] = std::max(radius[s], (particles.positions[i] - centre[s]).norm());
  }
  // Acceleration of each spheroid: equal and opposite pair forces along the line of centres.
  Vectors acceleration(spheroids, Eigen::Vector3d::Zero());
  for (std::size_t s = 0; s < spheroids; ++s) {
    for (std::size_t t = s + 1; t < spheroids; ++t) {
      if (!(mass[s] > 0.0 && mass[t] > 0.0)) continue;
      const Eigen::Vector3d line = centre[t] - centre[s];
      const double distance = line.norm();
      if (distance == 0.0 || distance - radius[s] - radius[t] > parameters.range) continue;
      const Eigen::Vector3d pair_force =
          (parameters.strength * mass[s] * mass[t] / (mass[s] + mass[t]) / distance) * line;
      acceleration[s] += pair_force / mass[s];
      acceleration[t] -= pair_force / mass[t];
    }
  }
  for (std::size_t i = 0; i < particles.size(); ++i) {
    forces[i] += particles.masses[i] * acceleration[particles.spheroid[i]];
  }
}

void apply_collisions(const ElasticCollisions& parameters, ParticleSystem& particles,
                      const NeighbourTable& pairs, int threads) {
  const std::size_t count = particles.size();
  Vectors change(count, Eigen::Vector3d::Zero());
  const double contact2 = parameters.contact_distance * parameters.contact_distance;
  const auto n = static_cast<std::int64_t>(count);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      if (particles.spheroid[j] == particles.spheroid[i]) continue;
      const Eigen::Vector3d offset = particles.positions[i] - particles.positions[j];
      const double r2 = offset.squaredNorm();
      if (r2 >= contact2 || r2 == 0.0) continue;
      const double approach = (particles.velocities[i] - particles.velocities[j]).dot(offset);
      if (approach >= 0.0) continue;  // separating pairs do not collide
      const double mi = particles.masses[i];
      const double mj = particles.masses[j];
      dv -= ((1.0 + parameters.restitution) * mj / (mi + mj) * approach / r2) * offset;
    }
    change[i] = dv;
  }
  for (std::size_t i = 0; i < count; ++i) particles.velocities[i] += change[i];
}

}  // namespace biofab::detail
