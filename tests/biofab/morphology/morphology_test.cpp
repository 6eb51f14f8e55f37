// Doublet morphology against the geometry of spheres sampled as a scene samples them
// (biofab::sample_sphere, jitter 0.25): the targets of issue 13, item 6.
#include "fabcore/constants.h"
#include "biofab/morphology.h"
#include "biofab/particles.h"

#include "fabcore/error.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace {

using fabcore::pi;

// A spheroid as a scene samples it: `count` particles in the sphere, each standing for its
// share of the sphere's volume.
struct Spheroid {
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> volumes;
};

Spheroid sampled(const Eigen::Vector3d& centre, double radius, std::size_t count, std::uint64_t seed) {
  Spheroid s;
  s.positions = biofab::sample_sphere(centre, radius, count, seed);
  s.volumes.assign(s.positions.size(), biofab::particle_volume(radius, count));
  return s;
}

biofab::DoubletMorphology measure(const Spheroid& first, const Spheroid& second,
                                  const biofab::MorphologyOptions& options = {}) {
  return biofab::measure_doublet(first.positions, first.volumes, second.positions, second.volumes, options);
}

// Two unit spheres of 400 particles each, their centres `distance` apart along x (the axis
// a scene's spheroids lie on), sampled with seeds 2 seed and 2 seed + 1.
biofab::DoubletMorphology unit_pair(double distance, std::size_t count, std::uint64_t seed) {
  return measure(sampled(Eigen::Vector3d(-0.5 * distance, 0, 0), 1.0, count, 2 * seed),
                 sampled(Eigen::Vector3d(0.5 * distance, 0, 0), 1.0, count, 2 * seed + 1));
}

constexpr std::size_t resolution = 400;  // particles per unit sphere, issue 13's targets
constexpr int samplings = 6;             // seeds over which the targets are met on average

TEST(AppMorphology, OverlappingSpheresReadTheirIntersectionCircle) {
  // Spheres of radius 1 at centre distance d meet on a circle of diameter 2 sqrt(1 - d^2/4):
  // 1.2 at d = 1.6 and 1.6 at d = 1.2. Target: within 5 % (the mean over samplings; each
  // sampling's own scatter is the noise, bounded in FrameToFrameNoiseAtFixedGeometry).
  for (double d : {1.6, 1.2}) {
    const double exact = 2.0 * std::sqrt(1.0 - 0.25 * d * d);
    double contact = 0.0, length = 0.0, width = 0.0;
    for (int seed = 1; seed <= samplings; ++seed) {
      const biofab::DoubletMorphology m = unit_pair(d, resolution, static_cast<std::uint64_t>(seed));
      std::printf("d = %.1f, sampling %d: length %.4f width %.4f contact %.4f sin2theta %.4f\n", d, seed, m.length,
                  m.width, m.contact_length, m.sin2theta);
      contact += m.contact_length / samplings;
      length += m.length / samplings;
      width += m.width / samplings;
    }
    std::printf("d = %.1f: mean contact %.4f (exact %.4f, %+.1f %%)\n", d, contact, exact,
                100.0 * (contact / exact - 1.0));
    EXPECT_NEAR(contact, exact, 0.05 * exact) << "d = " << d;
    // The outline of the material: within 3 % of the spheres' extent along and across.
    EXPECT_NEAR(length, d + 2.0, 0.03 * (d + 2.0)) << "d = " << d;
    EXPECT_NEAR(width, 2.0, 0.03 * 2.0) << "d = " << d;
  }
}

TEST(AppMorphology, TouchingSpheresReadASmallNeck) {
  // Exact: no neck. The smoothing alone would bridge the touching point over about half
  // the radius at 400 particles; target: a neck radius below 0.3 at 400 and 1 600.
  for (std::size_t count : {resolution, 4 * resolution}) {
    const int seeds = count == resolution ? samplings : 3;
    for (int seed = 1; seed <= seeds; ++seed) {
      const biofab::DoubletMorphology m = unit_pair(2.0, count, static_cast<std::uint64_t>(seed));
      std::printf("touching, %zu per sphere, sampling %d: neck radius %.4f sin2theta %.4f lobe radius %.4f\n", count,
                  seed, 0.5 * m.contact_length, m.sin2theta, m.lobe_radius);
      EXPECT_LT(0.5 * m.contact_length, 0.3) << count << " per sphere, sampling " << seed;
      // Two whole spheres: the lobes keep the radius of the spheres.
      EXPECT_NEAR(m.lobe_radius, 1.0, 0.01);
      EXPECT_NEAR(m.length, 4.0, 0.03 * 4.0);
    }
  }
}

TEST(AppMorphology, SeparatedSpheresHaveNoContact) {
  const biofab::DoubletMorphology m = unit_pair(2.4, resolution, 1);
  EXPECT_EQ(m.contact_length, 0.0);
  EXPECT_EQ(m.sin2theta, 0.0);
  EXPECT_NEAR(m.length, 4.4, 0.03 * 4.4);
}

TEST(AppMorphology, OneSphereOfTwiceTheVolumeIsCompleteFusion) {
  // Two spheroids of radius 1 fused at constant volume into one sphere of radius 2^(1/3):
  // sin^2 theta = 1 with the lobes' current radius (Pokluda et al. 1997). Target: within
  // 0.03, whether the two spheroids' particles are intermixed or each fills one half.
  const double big = std::cbrt(2.0);
  const Spheroid all = sampled(Eigen::Vector3d(0.3, 0.1, -0.2), big, 2 * resolution, 7);
  for (bool halves : {false, true}) {
    Spheroid first, second;
    // Intermixed: alternate sites of the sampling lattice (a checkerboard; the sampling's
    // order is spatial, so alternate indices would be alternate layers).
    const double spacing = biofab::particle_spacing(big, 2 * resolution);
    const auto site_parity = [&](const Eigen::Vector3d& x) {
      const Eigen::Vector3d site = (x - Eigen::Vector3d(0.3, 0.1, -0.2)) / spacing;
      return (std::lround(site.x()) + std::lround(site.y()) + std::lround(site.z())) % 2 == 0;
    };
    for (std::size_t i = 0; i < all.positions.size(); ++i) {
      Spheroid& to = (halves ? all.positions[i].x() < 0.3 : site_parity(all.positions[i])) ? first : second;
      to.positions.push_back(all.positions[i]);
      to.volumes.push_back(all.volumes[i]);
    }
    const biofab::DoubletMorphology m = measure(first, second);
    std::printf("one sphere, %s: sin2theta %.4f lobe radius %.4f contact %.4f width %.4f length %.4f\n",
                halves ? "halves" : "intermixed", m.sin2theta, m.lobe_radius, m.contact_length, m.width, m.length);
    EXPECT_NEAR(m.sin2theta, 1.0, 0.03) << (halves ? "halves" : "intermixed");
    EXPECT_NEAR(m.lobe_radius, big, 0.03 * big);
    EXPECT_NEAR(m.width, 2.0 * big, 0.03 * 2.0 * big);
  }
}

TEST(AppMorphology, FrameToFrameNoiseAtFixedGeometry) {
  // One sampled doublet at d = 1.6 followed through frames in which the geometry does not
  // change: each particle moves by up to 0.01 spacings, the doublet turns by 0.5 degree
  // about its axis (its rim moves by 0.04 spacings) and shifts by a fraction of a spacing.
  // Target: sin^2 theta changes by less than 0.01 from one frame to the next.
  const double spacing = biofab::particle_spacing(1.0, resolution);
  Spheroid first = sampled(Eigen::Vector3d(-0.8, 0, 0), 1.0, resolution, 2);
  Spheroid second = sampled(Eigen::Vector3d(0.8, 0, 0), 1.0, resolution, 3);
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double previous = -1.0, largest = 0.0;
  for (int frame = 0; frame < 20; ++frame) {
    const Eigen::AngleAxisd turn(0.5 * frame * pi / 180.0, Eigen::Vector3d::UnitX());
    const Eigen::Vector3d shift = 0.37 * spacing * frame / 20.0 * Eigen::Vector3d(1.0, 0.6, -0.3);
    Spheroid a = first, b = second;
    for (Spheroid* s : {&a, &b})
      for (Eigen::Vector3d& p : s->positions) p = turn * p + shift;
    const double s2 = measure(a, b).sin2theta;
    if (previous >= 0.0) largest = std::max(largest, std::abs(s2 - previous));
    previous = s2;
    for (Spheroid* s : {&first, &second})
      for (Eigen::Vector3d& p : s->positions)
        p += 0.01 * spacing * Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
  }
  std::printf("largest frame-to-frame change of sin2theta: %.5f\n", largest);
  EXPECT_LT(largest, 0.01);
}

TEST(AppMorphology, RigidMotionLeavesTheReadingAsItWas) {
  // The image grid moves with the doublet: a shift by a fraction of a spacing and a turn
  // about the viewing direction change nothing but rounding.
  const double spacing = biofab::particle_spacing(1.0, resolution);
  const Spheroid first = sampled(Eigen::Vector3d(-0.8, 0, 0), 1.0, resolution, 2);
  const Spheroid second = sampled(Eigen::Vector3d(0.8, 0, 0), 1.0, resolution, 3);
  const biofab::DoubletMorphology reference = measure(first, second);
  Spheroid a = first, b = second;
  const Eigen::AngleAxisd turn(0.3, Eigen::Vector3d::UnitZ());
  for (Spheroid* s : {&a, &b})
    for (Eigen::Vector3d& p : s->positions) p = turn * p + spacing * Eigen::Vector3d(0.37, -0.21, 0.11);
  const biofab::DoubletMorphology moved = measure(a, b);
  EXPECT_NEAR(moved.length, reference.length, 1e-6);
  EXPECT_NEAR(moved.width, reference.width, 1e-6);
  EXPECT_NEAR(moved.contact_length, reference.contact_length, 1e-6);
  EXPECT_NEAR(moved.sin2theta, reference.sin2theta, 1e-6);
}

TEST(AppMorphology, ResultsDoNotDependOnTheThreadCount) {
  // Large enough for the grid to be shared among threads: every sample is written by one
  // thread in one order, so 1 and 2 threads agree to the last bit.
  const Spheroid first = sampled(Eigen::Vector3d(-0.8, 0, 0), 1.0, 4 * resolution, 2);
  const Spheroid second = sampled(Eigen::Vector3d(0.8, 0, 0), 1.0, 4 * resolution, 3);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const biofab::DoubletMorphology one = measure(first, second);
  omp_set_num_threads(2);
  const biofab::DoubletMorphology two = measure(first, second);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.length, two.length);
  EXPECT_EQ(one.width, two.width);
  EXPECT_EQ(one.contact_length, two.contact_length);
  EXPECT_EQ(one.sin2theta, two.sin2theta);
}

TEST(AppMorphology, AParticleFlungFarAwayCostsNoMemory) {
  // A diverging run can leave particles far from the doublet: the grid is coarsened to its
  // size limit instead of growing with the distance, and the reading stays finite.
  Spheroid first = sampled(Eigen::Vector3d(-0.8, 0, 0), 1.0, resolution, 2);
  const Spheroid second = sampled(Eigen::Vector3d(0.8, 0, 0), 1.0, resolution, 3);
  first.positions.front() = Eigen::Vector3d(1e12, -3e11, 7e11);
  const biofab::DoubletMorphology m = measure(first, second);
  EXPECT_TRUE(std::isfinite(m.length) && std::isfinite(m.width) && std::isfinite(m.contact_length));
  EXPECT_GE(m.sin2theta, 0.0);
  EXPECT_LE(m.sin2theta, 1.0);
}

TEST(AppMorphology, TruncatedSphereRadius) {
  // Pokluda et al. 1997: two spheres of radius a cut at h = sqrt(a^2 - x^2) from their
  // centres hold 2 pi/3 (a + h)^2 (2a - h).
  const double volume = 2.0 * 4.0 / 3.0 * pi;  // two unit spheres
  EXPECT_NEAR(biofab::truncated_sphere_radius(volume, 0.0), 1.0, 1e-12);
  const double one = std::cbrt(2.0);  // all of it in one sphere
  EXPECT_NEAR(biofab::truncated_sphere_radius(volume, one), one, 1e-12);
  EXPECT_NEAR(biofab::truncated_sphere_radius(volume, 2.0), 2.0, 1e-12);
  for (double a : {0.9, 1.0, 1.1}) {
    const double x = 0.6 * a, h = std::sqrt(a * a - x * x);
    const double v = 2.0 * pi / 3.0 * (a + h) * (a + h) * (2.0 * a - h);
    EXPECT_NEAR(biofab::truncated_sphere_radius(v, x), a, 1e-12);
  }
  EXPECT_THROW(biofab::truncated_sphere_radius(0.0, 0.5), fabcore::InputError);
  EXPECT_THROW(biofab::truncated_sphere_radius(1.0, -0.1), fabcore::InputError);
}

TEST(AppMorphology, WidthIsMeasuredInTheMicroscopeProjection) {
  // A doublet stretched three times along z: seen along z the width is the x-y extent (2),
  // seen along y it is the z extent (6).
  auto stretched = [](const Eigen::Vector3d& centre, std::uint64_t seed) {
    Spheroid s = sampled(centre, 1.0, resolution, seed);
    for (Eigen::Vector3d& p : s.positions) p.z() = centre.z() + 3.0 * (p.z() - centre.z());
    for (double& v : s.volumes) v *= 3.0;
    return s;
  };
  const Spheroid first = stretched(Eigen::Vector3d(-1, 0, 0), 1), second = stretched(Eigen::Vector3d(1, 0, 0), 2);
  biofab::MorphologyOptions from_above;
  biofab::MorphologyOptions from_side;
  from_side.view = Eigen::Vector3d::UnitY();
  EXPECT_NEAR(measure(first, second, from_above).width, 2.0, 0.06 * 2.0);
  EXPECT_NEAR(measure(first, second, from_side).width, 6.0, 0.06 * 6.0);
}

TEST(AppMorphology, AdjacentPairsFollowCentreDistance) {
  const std::vector<Eigen::Vector3d> centres = {{0, 0, 0}, {5, 0, 0}, {2, 0, 0}, {2, 2.5, 0}};
  const auto pairs = biofab::adjacent_pairs(centres);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], std::make_pair(0u, 2u));
  EXPECT_EQ(pairs[1], std::make_pair(2u, 3u));
  EXPECT_EQ(pairs[2], std::make_pair(1u, 2u));
  EXPECT_TRUE(biofab::adjacent_pairs({{0, 0, 0}}).empty());
}

TEST(AppMorphology, PairsFromParticleIds) {
  // Spheres of radii 1, 1 and 2 at the same spacing; the pairs in the order of the tree.
  const Spheroid a = sampled(Eigen::Vector3d(0, 0, 0), 1.0, resolution, 1);
  const Spheroid b = sampled(Eigen::Vector3d(1.6, 0, 0), 1.0, resolution, 2);
  const Spheroid c = sampled(Eigen::Vector3d(4.2, 0, 0), 2.0, 8 * resolution, 3);
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> volumes;
  std::vector<std::uint32_t> ids;
  std::uint32_t id = 0;
  for (const Spheroid* s : {&a, &b, &c}) {
    positions.insert(positions.end(), s->positions.begin(), s->positions.end());
    volumes.insert(volumes.end(), s->volumes.begin(), s->volumes.end());
    ids.insert(ids.end(), s->positions.size(), id++);
  }
  const auto pairs = biofab::adjacent_pairs({{0, 0, 0}, {1.6, 0, 0}, {4.2, 0, 0}});
  const auto m = biofab::measure_pairs(positions, ids, volumes, pairs);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].first, 0u);
  EXPECT_EQ(m[0].second, 1u);
  EXPECT_EQ(m[1].first, 1u);
  EXPECT_EQ(m[1].second, 2u);
  // Spheres of radii 1 and 2 with centres 2.6 apart meet on the circle where x^2 + y^2 = 1
  // meets (x - 2.6)^2 + y^2 = 4, x = (1 - 4 + 2.6^2) / 5.2: within 5 % as for equal spheres.
  const double x = (1.0 - 4.0 + 2.6 * 2.6) / 5.2;
  std::printf("radii 1 and 2: contact %.4f (exact %.4f)\n", m[1].contact_length, 2.0 * std::sqrt(1.0 - x * x));
  EXPECT_NEAR(m[1].contact_length, 2.0 * std::sqrt(1.0 - x * x), 0.05 * 2.0 * std::sqrt(1.0 - x * x));
  EXPECT_THROW(biofab::measure_pairs(positions, ids, std::vector<double>(3, 1.0), pairs), fabcore::InputError);
  EXPECT_THROW(biofab::measure_pairs(positions, ids, volumes, {{0, 3}}), fabcore::InputError);
}

TEST(AppMorphology, RefusesWhatIsNoDoublet) {
  const Spheroid a = sampled(Eigen::Vector3d(-1, 0, 0), 1.0, 50, 1);
  Spheroid b = sampled(Eigen::Vector3d(1, 0, 0), 1.0, 50, 2);
  EXPECT_THROW(biofab::measure_doublet(a.positions, a.volumes, {}, {}), fabcore::InputError);
  EXPECT_THROW(biofab::measure_doublet(a.positions, a.volumes, b.positions, {1.0}), fabcore::InputError);
  b.volumes[3] = 0.0;
  EXPECT_THROW(measure(a, b), fabcore::InputError);
  b.volumes[3] = a.volumes[3];
  b.positions[5].x() = std::nan("");
  EXPECT_THROW(measure(a, b), fabcore::InputError);
}

}  // namespace
