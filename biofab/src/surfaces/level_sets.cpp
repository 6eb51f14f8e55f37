// Spheroid surfaces as OpenVDB narrow-band level sets (surfaces.h; thesis 4.1.1). The only
// translation unit of biofab that includes OpenVDB; it is left out of a build without it
// (level_sets_disabled.cpp stands in).
#include "biofab/surfaces.h"

#include "fabcore/error.h"
#include "fabcore/kd_tree.h"
#include "output/state_io.h"
#include "surfaces/surfaces_internal.h"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetAdvect.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/global_control.h>

#include <omp.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <sstream>

namespace biofab {

bool surfaces_available() { return true; }

namespace {

using openvdb::FloatGrid;
using openvdb::Vec3SGrid;
using VelocityField = openvdb::tools::DiscreteField<Vec3SGrid, openvdb::tools::BoxSampler>;

// OpenVDB's TBB tools run with the run's thread count (0: TBB's default) while it lives.
class ThreadLimit {
public:
  explicit ThreadLimit(int threads) {
    if (threads > 0) limit_.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  }

private:
  std::optional<tbb::global_control> limit_;
};

// The particles of one spheroid as ParticlesToLevelSet reads them, each a ball of `radius`.
class ParticleBalls {
public:
  using PosType = openvdb::Vec3R;
  ParticleBalls(const std::vector<Eigen::Vector3d>& positions, std::vector<std::size_t> members, double radius)
      : positions_(positions), members_(std::move(members)), radius_(radius) {}
  std::size_t size() const { return members_.size(); }
  void getPos(std::size_t n, openvdb::Vec3R& xyz) const {
    const Eigen::Vector3d& p = positions_[members_[n]];
    xyz = openvdb::Vec3R(p.x(), p.y(), p.z());
  }
  void getPosRad(std::size_t n, openvdb::Vec3R& xyz, openvdb::Real& radius) const {
    getPos(n, xyz);
    radius = radius_;
  }

private:
  const std::vector<Eigen::Vector3d>& positions_;
  std::vector<std::size_t> members_;
  double radius_;
};

// A level set of the particles: each a ball of one spacing (which closes the gaps between
// neighbours; at least 1.5 voxels), then eroded until it holds the particles' own volume `volume` (two Newton steps
// on the volume as a function of the offset, whose derivative is the area).
FloatGrid::Ptr particle_level_set(const std::vector<Eigen::Vector3d>& positions, std::vector<std::size_t> members,
                                  double spacing, double volume, const openvdb::math::Transform& transform,
                                  double half_width) {
  const double voxel = transform.voxelSize()[0];
  FloatGrid::Ptr grid = FloatGrid::create(static_cast<float>(voxel * half_width));
  grid->setTransform(transform.copy());
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  openvdb::tools::ParticlesToLevelSet<FloatGrid> raster(*grid);
  raster.setRmin(0.0);
  // Balls of at least 1.5 voxels (ParticlesToLevelSet's smallest resolved radius).
  raster.rasterizeSpheres(ParticleBalls(positions, std::move(members), std::max(spacing, 1.5 * voxel)));
  raster.finalize(true);
  // First-order upwind renormalisation between the erosion's half-voxel steps (OpenVDB's
  // default, fifth-order WENO with second-order Runge-Kutta, took twice as long; the volume is
  // matched afterwards either way).
  openvdb::tools::LevelSetFilter<FloatGrid> filter(*grid);
  filter.setSpatialScheme(openvdb::math::FIRST_BIAS);
  filter.setTemporalScheme(openvdb::math::TVD_RK1);
  for (int round = 0; round < 2; ++round) {
    const double area = openvdb::tools::levelSetArea(*grid);
    if (!(area > 0.0)) break;
    const double offset = (openvdb::tools::levelSetVolume(*grid) - volume) / area;
    if (std::abs(offset) < 0.05 * voxel) break;
    filter.offset(static_cast<float>(offset));
  }
  return grid;
}

// Every triangle and quad (split in two) of the zero level of `grid`, as group `group` of `mesh`.
void append_mesh(const FloatGrid& grid, double adaptivity, const std::string& group, fabcore::MeshData& mesh) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, triangles, quads, 0.0, adaptivity);
  const fabcore::Index base = static_cast<fabcore::Index>(mesh.positions.size());
  // Each coordinate as the shortest decimal that reads back as the same float, so the OBJ
  // files hold seven digits, not the seventeen of the float's exact double.
  auto shortest = [](float x) {
    char text[32];
    const std::to_chars_result end = std::to_chars(text, text + sizeof text - 1, x);
    *end.ptr = '\0';
    return std::strtod(text, nullptr);
  };
  for (const openvdb::Vec3s& p : points) mesh.positions.emplace_back(shortest(p.x()), shortest(p.y()), shortest(p.z()));
  const fabcore::Index group_index = static_cast<fabcore::Index>(mesh.group_names.size());
  mesh.group_names.push_back(group);
  // volumeToMesh winds its polygons clockwise seen from outside; reversed, the normals point out.
  for (const openvdb::Vec3I& t : triangles) {
    mesh.add_face({base + t[2], base + t[1], base + t[0]});
    mesh.face_groups.push_back(group_index);
  }
  for (const openvdb::Vec4I& q : quads) {
    mesh.add_face({base + q[2], base + q[1], base + q[0]});
    mesh.add_face({base + q[3], base + q[2], base + q[0]});
    mesh.face_groups.push_back(group_index);
    mesh.face_groups.push_back(group_index);
  }
}

FloatGrid::Ptr union_of(const std::vector<FloatGrid::Ptr>& grids) {
  FloatGrid::Ptr result = grids.front()->deepCopy();
  for (std::size_t k = 1; k < grids.size(); ++k) result = openvdb::tools::csgUnionCopy(*result, *grids[k]);
  return result;
}

bool has_interior(const FloatGrid& grid) {
  for (auto value = grid.cbeginValueAll(); value; ++value)
    if (*value < 0.0f) return true;
  return false;
}

// Distance from each of `vertices` to the zero level of `other`, in
// voxels: its level-set value inside the narrow band (less a voxel of margin), and the
// distance to the nearest of `other_vertices` beyond it.
double largest_distance(const std::vector<Eigen::Vector3d>& vertices, const FloatGrid& other,
                        const std::vector<Eigen::Vector3d>& other_vertices, double voxel, double half_width) {
  const auto accessor = other.getConstAccessor();
  const openvdb::tools::GridSampler<FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler(
      accessor, other.transform());
  std::optional<fabcore::KdTree> tree;  // built only when a vertex lies beyond the band
  std::vector<fabcore::Neighbour> nearest;
  double largest = 0.0;
  for (const Eigen::Vector3d& p : vertices) {
    double distance = std::abs(static_cast<double>(sampler.wsSample(openvdb::Vec3R(p.x(), p.y(), p.z()))));
    if (distance >= (half_width - 1.0) * voxel) {
      if (!tree) tree.emplace(other_vertices);
      tree->knn(p, 1, nearest);
      distance = nearest.empty() ? distance : std::sqrt(nearest.front().squared_distance);
    }
    largest = std::max(largest, distance);
  }
  return largest / voxel;
}

// The narrow-band level set of a sphere.
FloatGrid::Ptr sphere_level_set(double radius, const Eigen::Vector3d& centre, double voxel, double half_width) {
  return openvdb::tools::createLevelSetSphere<FloatGrid>(
      static_cast<float>(radius),
      openvdb::Vec3f(static_cast<float>(centre.x()), static_cast<float>(centre.y()), static_cast<float>(centre.z())),
      static_cast<float>(voxel), static_cast<float>(half_width));
}

}  // namespace

struct SurfaceTracker::Impl {
  SurfaceSettings settings;
  int threads = 0;
  std::optional<std::pair<std::uint32_t, std::uint32_t>> doublet;  // the first adjacent pair
  Eigen::Vector3d view = Eigen::Vector3d::UnitZ();
  double voxel = 0.0;
  openvdb::math::Transform::Ptr transform;
  std::vector<double> spacings;               // particle spacing per spheroid
  std::vector<FloatGrid::Ptr> advected;        // advect mode: one level set per spheroid
  std::vector<Eigen::Vector3d> previous;       // positions at the last call

  std::vector<std::vector<std::size_t>> members(const ParticleSystem& particles) const {
    std::vector<std::vector<std::size_t>> result(spacings.size());
    for (std::size_t i = 0; i < particles.size(); ++i) result[particles.spheroid[i]].push_back(i);
    return result;
  }

  std::vector<FloatGrid::Ptr> direct(const ParticleSystem& particles) const {
    std::vector<std::vector<std::size_t>> groups = members(particles);
    const std::vector<double> sampled = particles.sampled_volumes();
    std::vector<double> volumes(groups.size(), 0.0);
    for (std::size_t i = 0; i < particles.size(); ++i) volumes[particles.spheroid[i]] += sampled[i];
    std::vector<FloatGrid::Ptr> grids;
    for (std::size_t k = 0; k < groups.size(); ++k)
      grids.push_back(particle_level_set(particles.positions, std::move(groups[k]), spacings[k], volumes[k],
                                         *transform, settings.half_width));
    return grids;
  }

  // The particles' motion over dt at the mid-points of their paths, spread over the voxels of
  // the narrow bands with a kernel of two spacings (Shepard's normalised weights, so a rigid
  // motion is reproduced exactly; voxels out of every particle's reach keep zero).
  Vec3SGrid::Ptr velocity_grid(const ParticleSystem& particles, double dt) const {
    const std::size_t n = particles.size();
    std::vector<Eigen::Vector3d> mid(n), velocity(n);
    for (std::size_t i = 0; i < n; ++i) {
      mid[i] = 0.5 * (previous[i] + particles.positions[i]);
      velocity[i] = (particles.positions[i] - previous[i]) / dt;
    }
    const double h = 2.0 * *std::max_element(spacings.begin(), spacings.end());
    const fabcore::KdTree tree(mid);
    Vec3SGrid::Ptr grid = Vec3SGrid::create(openvdb::Vec3s(0.0f));
    grid->setTransform(transform->copy());
    for (const FloatGrid::Ptr& set : advected) grid->tree().topologyUnion(set->tree());
    grid->tree().voxelizeActiveTiles();
    openvdb::tree::LeafManager<openvdb::Vec3STree> leaves(grid->tree());
    const long count = static_cast<long>(leaves.leafCount());
    // The Shepard average at one voxel; voxels are independent, so any thread count gives the same grid.
    auto average = [&](const openvdb::Coord& voxel, std::vector<fabcore::Neighbour>& near) -> std::optional<openvdb::Vec3s> {
      const openvdb::Vec3d w = transform->indexToWorld(voxel);
      tree.radius_search(Eigen::Vector3d(w.x(), w.y(), w.z()), h, near);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double weight = 0.0;
      for (const fabcore::Neighbour& neighbour : near) {
        const double q = 1.0 - neighbour.squared_distance / (h * h);
        sum += q * q * q * velocity[neighbour.index];
        weight += q * q * q;
      }
      if (!(weight > 0.0)) return std::nullopt;
      const Eigen::Vector3d v = sum / weight;
      return openvdb::Vec3s(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
    };
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
    {
      std::vector<fabcore::Neighbour> near;
#pragma omp for schedule(static)
      for (long l = 0; l < count; ++l)
        for (auto voxel = leaves.leaf(static_cast<std::size_t>(l)).beginValueOn(); voxel; ++voxel)
          if (const std::optional<openvdb::Vec3s> v = average(voxel.getCoord(), near)) voxel.setValue(*v);
    }
    return grid;
  }
};

SurfaceTracker::SurfaceTracker(const Scene& scene, const ParticleSystem& particles, int threads)
    : impl_(std::make_unique<Impl>()) {
  openvdb::initialize();
  Impl& s = *impl_;
  s.settings = scene.output.surface;
  s.threads = threads;
  s.voxel = surface_voxel_size(s.settings, scene);
  s.transform = openvdb::math::Transform::createLinearTransform(s.voxel);
  for (const SpheroidSpec& spec : scene.spheroids) s.spacings.push_back(particle_spacing(spec.radius, spec.particles));
  s.previous = particles.positions;
  std::vector<Eigen::Vector3d> centres;
  for (const SpheroidSpec& spec : scene.spheroids) centres.push_back(spec.center);
  const auto pairs = adjacent_pairs(centres);
  if (!pairs.empty()) s.doublet = pairs.front();
  s.view = scene.output.view;
  const ThreadLimit limit(threads);
  if (s.settings.mode == SurfaceMode::Advect)
    for (const SpheroidSpec& spec : scene.spheroids)
      s.advected.push_back(sphere_level_set(spec.radius, spec.center, s.voxel, s.settings.half_width));
}

SurfaceTracker::~SurfaceTracker() = default;

double SurfaceTracker::voxel_size() const { return impl_->voxel; }

std::string SurfaceTracker::save_state() const {
  const Impl& s = *impl_;
  detail::StateWriter out;
  out.put(s.previous);
  // The grids in OpenVDB's own lossless stream format (full float values).
  std::ostringstream grids(std::ios::binary);
  openvdb::GridPtrVec list(s.advected.begin(), s.advected.end());
  openvdb::io::Stream(grids).write(list);
  out.put(static_cast<std::uint64_t>(s.advected.size()));
  out.put(grids.str());
  return out.bytes();
}

void SurfaceTracker::restore_state(const std::string& bytes, const std::string& source) {
  Impl& s = *impl_;
  detail::StateReader in(bytes, source);
  std::vector<Eigen::Vector3d> previous;
  in.get(previous);
  const auto count = in.get<std::uint64_t>();
  std::string grids;
  in.get(grids);
  if (!in.at_end()) in.fail("bytes after the surfaces");
  if (previous.size() != s.previous.size() || count != s.advected.size())
    in.fail("surfaces of another scene");
  std::vector<FloatGrid::Ptr> advected;
  try {
    std::istringstream stream(grids, std::ios::binary);
    openvdb::io::Stream reader(stream);
    const openvdb::GridPtrVecPtr list = reader.getGrids();
    for (const openvdb::GridBase::Ptr& grid : *list) {
      FloatGrid::Ptr level_set = openvdb::gridPtrCast<FloatGrid>(grid);
      if (!level_set) in.fail("a surface grid that is not a level set");
      advected.push_back(level_set);
    }
  } catch (const openvdb::Exception& error) {
    in.fail(std::string("its surfaces do not read: ") + error.what());
  }
  if (advected.size() != count) in.fail("surfaces of another scene");
  s.previous = std::move(previous);
  s.advected = std::move(advected);
}

void SurfaceTracker::advance(const ParticleSystem& particles, double dt) {
  Impl& s = *impl_;
  if (s.settings.mode == SurfaceMode::Advect && dt > 0.0) {
    const ThreadLimit limit(s.threads);
    const Vec3SGrid::Ptr velocity = s.velocity_grid(particles, dt);
    const VelocityField field(*velocity);
    for (std::size_t k = 0; k < s.advected.size(); ++k) {
      openvdb::tools::LevelSetAdvection<FloatGrid, VelocityField> advection(*s.advected[k], field);
      advection.setSpatialScheme(openvdb::math::HJWENO5_BIAS);
      advection.setTemporalScheme(openvdb::math::TVD_RK2);
      advection.advect(0.0f, static_cast<float>(dt));
      if (!has_interior(*s.advected[k]))
        throw fabcore::NumericalError("output.surface: the advected surface of spheroid " + std::to_string(k) +
                                      " vanished (no voxel inside it is left); use a smaller voxel_size or mode "
                                      "\"particles\"");
    }
  }
  s.previous = particles.positions;
}

FrameSurface SurfaceTracker::extract(const ParticleSystem& particles) const {
  const Impl& s = *impl_;
  const ThreadLimit limit(s.threads);
  FrameSurface frame;
  const std::vector<FloatGrid::Ptr> direct = s.direct(particles);
  const std::vector<FloatGrid::Ptr>& own = s.settings.mode == SurfaceMode::Advect ? s.advected : direct;
  for (std::size_t k = 0; k < own.size(); ++k)
    append_mesh(*own[k], s.settings.adaptivity, "spheroid_" + std::to_string(k), frame.mesh);
  const FloatGrid::Ptr own_union = union_of(own);
  append_mesh(*own_union, s.settings.adaptivity, "union", frame.mesh);
  const detail::SoupMeasures measures = detail::group_measures(frame.mesh, "union");
  SurfaceMeasures& m = frame.measures;
  m.area = measures.area;
  m.volume = measures.volume;

  std::vector<FloatGrid::ConstAccessor> accessors;
  for (const FloatGrid::Ptr& grid : own) accessors.push_back(grid->getConstAccessor());
  std::size_t inside = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const Eigen::Vector3d& p = particles.positions[i];
    const openvdb::Vec3R index = s.transform->worldToIndex(openvdb::Vec3R(p.x(), p.y(), p.z()));
    if (openvdb::tools::BoxSampler::sample(accessors[particles.spheroid[i]], index) < 0.0f) ++inside;
  }
  if (s.doublet) {
    m.has_doublet = true;
    m.doublet = surface_doublet(frame.mesh, s.doublet->first, s.doublet->second, s.view, s.voxel, &m.silhouette);
  }
  m.inside_share = particles.size() > 0 ? static_cast<double>(inside) / static_cast<double>(particles.size()) : 1.0;

  if (s.settings.mode == SurfaceMode::Advect) {
    fabcore::MeshData reference;
    const FloatGrid::Ptr direct_union = union_of(direct);
    append_mesh(*direct_union, s.settings.adaptivity, "union", reference);
    const detail::SoupMeasures direct_measures = detail::group_measures(reference, "union");
    m.has_drift = true;
    m.volume_difference = direct_measures.volume > 0.0 ? m.volume / direct_measures.volume - 1.0 : 0.0;
    const std::vector<Eigen::Vector3d> ours = detail::group_vertices(frame.mesh, "union");
    const std::vector<Eigen::Vector3d>& theirs = reference.positions;
    m.distance_voxels = std::max(largest_distance(ours, *direct_union, theirs, s.voxel, s.settings.half_width),
                                     largest_distance(theirs, *own_union, ours, s.voxel, s.settings.half_width));
  }
  return frame;
}

fabcore::MeshData sphere_surface(double radius, const Eigen::Vector3d& centre, double voxel_size, double half_width,
                                 double adaptivity) {
  openvdb::initialize();
  fabcore::MeshData mesh;
  append_mesh(*sphere_level_set(radius, centre, voxel_size, half_width), adaptivity, "sphere", mesh);
  return mesh;
}

}  // namespace biofab
