// Adhesion links made on contact between particles of different spheroids (thesis 4.1):
// elastic-plastic springs that creep at their yield strain and break when over-stretched.
#include "forces/interactions_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace biofab::detail {

void AdhesionLinks::update(const Adhesion& parameters, const ParticleSystem& particles,
                           const InteractionParticles& known, const NeighbourTable& pairs) {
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
      // Touching: closer than the sum of the two particles' radii.
      if (r >= known.radii[i] + known.radii[j] || r <= 0.0) continue;
      const Link candidate{static_cast<Index>(i), j, r, parameters.modulus * 0.5 * (known.radii[i] + known.radii[j])};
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

double AdhesionLinks::largest_stiffness() const {
  double largest = 0.0;
  for (const Link& link : links_) largest = std::max(largest, link.stiffness);
  return largest;
}

double AdhesionLinks::add_forces(const Vectors& positions, int threads, Vectors* forces, Energy want) const {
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
        if (r > 0.0) force -= (link.stiffness * (r - link.rest_length) / r) * offset;
      }
      (*forces)[i] += force;
    }
  }
  double energy = 0.0;
  if (want == Energy::Sum) {
    for (const Link& link : links_) {
      const double stretch = (positions[link.first] - positions[link.second]).norm() - link.rest_length;
      energy += 0.5 * link.stiffness * stretch * stretch;
    }
  }
  return energy;
}

}  // namespace biofab::detail
