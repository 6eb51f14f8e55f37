// Power-field cross-field (Knöppel et al. 2013, Diamanti et al. 2014): complex unknowns per
// face in a local frame, the Levi-Civita transport across each interior edge, one Hermitian
// positive definite system factorised as such by fabcore's SparseCholesky. Boundary faces
// are eliminated as hard constraints.
#include "devfab/field.h"

#include "field/nested_dissection_internal.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"
#include "fabcore/sparse_cholesky.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

namespace devfab {
namespace {

using Complex = std::complex<double>;
constexpr double quarter = fabcore::pi / 2.0;

// The plane of a face, in which its unknown is an angle from e1 towards e2.
struct FaceFrame {
  Eigen::Vector3d e1, e2, normal, centroid;
  double angle_of(const Eigen::Vector3d& v) const { return std::atan2(v.dot(e2), v.dot(e1)); }
};

// x reduced to [-pi/4, pi/4).
double wrap_quarter(double x) { return x - quarter * std::floor(x / quarter + 0.5); }

// An entry below the diagonal of the system: column < row.
struct Block {
  Index column, row;
  Complex value;
};

// The faces the boundary holds: fixed[f] is 1 where face f keeps value[f], the fourth power
// of the direction of its longest boundary edge.
struct BoundaryConstraints {
  std::vector<std::uint8_t> fixed;
  std::vector<Complex> value;
};

// Hermitian system A u = b over the free faces: the real diagonal and, for each pair of
// neighbouring faces, the complex entry below the diagonal, in edge order; only the lower
// triangle, which is the part SparseCholesky reads.
struct PowerSystem {
  Index free_count = 0;
  std::vector<Index> unknown;  // per face: its unknown, invalid_index where it is fixed
  std::vector<double> diagonal;
  std::vector<Block> blocks;
  Eigen::VectorXcd rhs;
};

// The lower triangle of a Hermitian matrix, column by column: the real diagonal
// `diagonal` and the entries `blocks` below it (a pair of faces that shares several edges
// has several, summed in their order). Built in compressed form directly, without the
// memory of a triplet list.
template <class Block>
fabcore::ComplexSparseMatrix lower_hermitian_matrix(Index size, const std::vector<double>& diagonal,
                                                    const std::vector<Block>& blocks) {
  // Blocks grouped by column, keeping their order within a column, then by row.
  std::vector<Index> start(static_cast<std::size_t>(size) + 1, 0);
  for (const Block& b : blocks) ++start[b.column + 1];
  for (Index c = 0; c < size; ++c) start[c + 1] += start[c];
  std::vector<Index> order(blocks.size());
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index k = 0; k < blocks.size(); ++k) order[fill[blocks[k].column]++] = k;
  }
  for (Index c = 0; c < size; ++c)
    std::stable_sort(order.begin() + start[c], order.begin() + start[c + 1],
                     [&blocks](Index a, Index b) { return blocks[a].row < blocks[b].row; });

  fabcore::ComplexSparseMatrix matrix(static_cast<Eigen::Index>(size), static_cast<Eigen::Index>(size));
  matrix.resizeNonZeros(static_cast<Eigen::Index>(static_cast<std::size_t>(size) + blocks.size()));
  int* outer = matrix.outerIndexPtr();
  int* inner = matrix.innerIndexPtr();
  Complex* value = matrix.valuePtr();
  int n = 0;
  for (Index c = 0; c < size; ++c) {
    outer[c] = n;
    inner[n] = static_cast<int>(c), value[n++] = Complex(diagonal[c], 0.0);
    for (Index k = start[c]; k < start[c + 1]; ++k) {
      const Block& b = blocks[order[k]];
      if (inner[n - 1] == static_cast<int>(b.row))
        value[n - 1] += b.value;
      else
        inner[n] = static_cast<int>(b.row), value[n++] = b.value;
    }
  }
  outer[size] = n;
  matrix.resizeNonZeros(n);
  return matrix;
}

std::vector<FaceFrame> face_frames(const TriangleSurface& surface) {
  std::vector<FaceFrame> frames(surface.num_faces());
  for (Index f = 0; f < surface.num_faces(); ++f) {
    const auto& t = surface.triangles[f];
    frames[f].normal = surface.face_normal(f);
    frames[f].e1 = (surface.positions[t[1]] - surface.positions[t[0]]).normalized();
    frames[f].e2 = frames[f].normal.cross(frames[f].e1);
    frames[f].centroid = surface.face_centroid(f);
  }
  return frames;
}

// Hard constraints: a boundary face follows its longest boundary edge.
BoundaryConstraints boundary_constraints(const TriangleSurface& surface, const std::vector<FaceFrame>& frames,
                                         const FieldOptions& options) {
  const std::size_t face_count = surface.num_faces();
  BoundaryConstraints constraints;
  constraints.value.assign(face_count, Complex(0.0, 0.0));
  constraints.fixed.assign(face_count, 0);
  if (!options.align_boundary) return constraints;
  std::vector<double> fixed_length(face_count, 0.0);
  for (Index e = 0; e < surface.num_edges(); ++e) {
    if (!surface.is_boundary_edge(e)) continue;
    const Index f = surface.edge_faces[e][0];
    const Eigen::Vector3d edge = surface.positions[surface.edge_vertices[e][1]] - surface.positions[surface.edge_vertices[e][0]];
    if (edge.norm() <= fixed_length[f]) continue;
    fixed_length[f] = edge.norm();
    constraints.fixed[f] = 1;
    constraints.value[f] = std::polar(1.0, 4.0 * frames[f].angle_of(edge));
  }
  return constraints;
}

// The connection Dirichlet energy: weight * |u_f transport - u_g|^2 per interior edge,
// with a fixed neighbour's share moved to the right-hand side.
void add_smoothness(const TriangleSurface& surface, const std::vector<FaceFrame>& frames,
                    const BoundaryConstraints& constraints, PowerSystem& system) {
  const std::vector<std::uint8_t>& fixed = constraints.fixed;
  const std::vector<Index>& unknown = system.unknown;
  for (Index e = 0; e < surface.num_edges(); ++e) {
    const Index f = surface.edge_faces[e][0];
    const Index g = surface.edge_faces[e][1];
    if (g == invalid_index) continue;
    const Eigen::Vector3d edge = surface.positions[surface.edge_vertices[e][1]] - surface.positions[surface.edge_vertices[e][0]];
    const double distance = (frames[f].centroid - frames[g].centroid).norm();
    // Faces folded onto each other (centroids that nearly coincide) would get an unbounded
    // weight that swamps the rest of the system; a thousand times the edge's own weight
    // on a regular mesh is the most any pair gets.
    const double weight = edge.norm() / std::max({distance, 1e-3 * edge.norm(), 1e-300});
    // u_g ~ u_f * transport for a field that does not turn across the edge.
    const Complex transport = std::polar(1.0, 4.0 * (frames[g].angle_of(edge) - frames[f].angle_of(edge)));
    if (!fixed[f]) system.diagonal[unknown[f]] += weight;
    if (!fixed[g]) system.diagonal[unknown[g]] += weight;
    if (!fixed[f] && !fixed[g]) {
      // Row f, column g holds -weight conj(transport); row g, column f its conjugate.
      if (unknown[f] > unknown[g])
        system.blocks.push_back({unknown[g], unknown[f], -weight * std::conj(transport)});
      else
        system.blocks.push_back({unknown[f], unknown[g], -weight * transport});
    } else if (!fixed[g]) {
      system.rhs(unknown[g]) += weight * constraints.value[f] * transport;
    } else if (!fixed[f]) {
      system.rhs(unknown[f]) += weight * constraints.value[g] * std::conj(transport);
    }
  }
}

// The soft alignment to the major principal direction, weighted by anisotropy and area.
void add_alignment(const TriangleSurface& surface, const Curvature& curvature, const std::vector<FaceFrame>& frames,
                   const BoundaryConstraints& constraints, const FieldOptions& options,
                   const std::vector<double>& multiplier, PowerSystem& system) {
  // The alignment energy is weight / length^2 times the anisotropy-weighted area integral of
  // |u - c|^2, while the Dirichlet energy is scale free: so the field trades curvature
  // alignment for smoothness over distances of about `length`, whatever the resolution.
  const double smoothing_length = options.smoothing_length * surface.bounding_box_diagonal();
  const double alignment_scale = options.alignment_weight / std::max(smoothing_length * smoothing_length, 1e-300);
  for (Index f = 0; f < surface.num_faces(); ++f) {
    if (constraints.fixed[f]) continue;
    const double anisotropy = curvature.face_anisotropy[f];
    const double weight = alignment_scale * anisotropy * multiplier[f] * surface.face_area(f);
    // A tiny pull towards zero keeps components without any constraint definite; it
    // scales |u|, never its angle.
    system.diagonal[system.unknown[f]] += weight + 1e-9;
    if (weight > 0.0) {
      const Complex target = std::polar(1.0, 4.0 * frames[f].angle_of(curvature.face_major_direction[f]));
      system.rhs(system.unknown[f]) += weight * target;
    }
  }
}

PowerSystem assemble_power_system(const TriangleSurface& surface, const Curvature& curvature,
                                  const std::vector<FaceFrame>& frames, const BoundaryConstraints& constraints,
                                  const FieldOptions& options, const std::vector<double>& multiplier) {
  const std::size_t face_count = surface.num_faces();
  PowerSystem system;
  system.unknown.assign(face_count, invalid_index);
  for (Index f = 0; f < face_count; ++f)
    if (!constraints.fixed[f]) system.unknown[f] = system.free_count++;
  system.diagonal.assign(system.free_count, 0.0);
  system.blocks.reserve(surface.num_edges());
  system.rhs = Eigen::VectorXcd::Zero(static_cast<Eigen::Index>(system.free_count));
  add_smoothness(surface, frames, constraints, system);
  add_alignment(surface, curvature, frames, constraints, options, multiplier, system);
  return system;
}

// The nested-dissection order of the free faces, from their centroids and the neighbours
// the off-diagonal blocks join.
std::vector<int> elimination_order(const PowerSystem& system, const std::vector<FaceFrame>& frames) {
  const Index free_count = system.free_count;
  std::vector<Index> neighbour_offsets(static_cast<std::size_t>(free_count) + 1, 0);
  for (const Block& b : system.blocks) ++neighbour_offsets[b.column + 1], ++neighbour_offsets[b.row + 1];
  for (Index i = 0; i < free_count; ++i) neighbour_offsets[i + 1] += neighbour_offsets[i];
  std::vector<Index> neighbours(neighbour_offsets.back());
  {
    std::vector<Index> fill(neighbour_offsets.begin(), neighbour_offsets.end() - 1);
    for (const Block& b : system.blocks) neighbours[fill[b.column]++] = b.row, neighbours[fill[b.row]++] = b.column;
  }
  std::vector<Eigen::Vector3d> free_centroids(free_count);
  for (Index f = 0; f < system.unknown.size(); ++f)
    if (system.unknown[f] != invalid_index) free_centroids[system.unknown[f]] = frames[f].centroid;
  return internal::nested_dissection_order(free_centroids, neighbour_offsets, neighbours);
}

// The fourth power of each face's direction: the solution on the free faces, the
// constraint on the fixed ones. A second system of the same pattern (other alignment
// weights) is factorised on the first one's analysis.
class PowerSolver {
public:
  std::vector<Complex> solve(const PowerSystem& system, const std::vector<FaceFrame>& frames,
                             const BoundaryConstraints& constraints) {
    std::vector<Complex> power = constraints.value;
    if (system.free_count == 0) return power;
    const fabcore::ComplexSparseMatrix matrix = lower_hermitian_matrix(system.free_count, system.diagonal, system.blocks);
    try {
      if (!solver_.analysed()) {
        // CHOLMOD keeps this ordering only when its factor is sparser than AMD's.
        solver_.analyse(matrix, elimination_order(system, frames));
      }
      solver_.factorise(matrix);
    } catch (const fabcore::NumericalError& error) {
      throw fabcore::NumericalError(std::string("cross-field: the smoothness system is not positive definite (") +
                                    error.what() + ")");
    }
    const Eigen::VectorXcd solution = solver_.solve(system.rhs);
    if (!solution.allFinite()) throw fabcore::NumericalError("cross-field: the solve returned non-finite values");
    for (Index f = 0; f < power.size(); ++f)
      if (!constraints.fixed[f]) power[f] = solution(system.unknown[f]);
    return power;
  }

private:
  fabcore::SparseCholesky solver_;
};

// Vertex crosses: corner-angle weighted mean of the fourth powers of the incident faces,
// in the tangent plane of the vertex normal.
void vertex_crosses(const TriangleSurface& surface, CrossField& field) {
  const std::size_t vertex_count = surface.num_vertices();
  field.vertex_normal = vertex_normals(surface);
  field.vertex_direction.resize(vertex_count);
  for (Index v = 0; v < vertex_count; ++v) {
    const Eigen::Vector3d& n = field.vertex_normal[v];
    Eigen::Vector3d a = n.unitOrthogonal();
    Eigen::Vector3d b = n.cross(a);
    Complex sum(0.0, 0.0);
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    for (Index k = surface.ring_offsets[v]; k < surface.ring_offsets[v + 1]; ++k) {
      const Index f = surface.ring_faces[k];
      if (f == invalid_index) continue;
      const Index next = k + 1 < surface.ring_offsets[v + 1] ? k + 1 : surface.ring_offsets[v];
      const Eigen::Vector3d u = surface.positions[surface.ring_vertices[k]] - surface.positions[v];
      const Eigen::Vector3d w = surface.positions[surface.ring_vertices[next]] - surface.positions[v];
      const double corner = std::atan2(u.cross(w).norm(), u.dot(w));
      const Eigen::Vector3d d = field.face_direction[f];
      if (first.isZero()) first = d;
      sum += corner * std::polar(1.0, 4.0 * std::atan2(d.dot(b), d.dot(a)));
    }
    Eigen::Vector3d direction;
    if (std::abs(sum) > 1e-12) {
      const double angle = std::arg(sum) / 4.0;
      direction = std::cos(angle) * a + std::sin(angle) * b;
    } else {
      direction = (first - first.dot(n) * n);
      direction = direction.norm() > 0.0 ? Eigen::Vector3d(direction.normalized()) : a;
    }
    field.vertex_direction[v] = direction;
  }
}

// Index of each interior vertex: the turn of the field relative to the discrete
// Levi-Civita transport around its fan, plus the angle defect (the holonomy).
std::vector<Singularity> singularities(const TriangleSurface& surface, const std::vector<FaceFrame>& frames,
                                       const std::vector<double>& theta) {
  std::vector<Singularity> found;
  for (Index v = 0; v < surface.num_vertices(); ++v) {
    if (surface.vertex_on_boundary[v]) continue;
    const Index begin = surface.ring_offsets[v], end = surface.ring_offsets[v + 1];
    double turn = 0.0;
    double angle_sum = 0.0;
    for (Index k = begin; k < end; ++k) {
      const Index previous = k == begin ? end - 1 : k - 1;
      const Index f = surface.ring_faces[previous];
      const Index g = surface.ring_faces[k];
      const Eigen::Vector3d edge = surface.positions[surface.ring_vertices[k]] - surface.positions[v];
      const double transported = theta[f] - frames[f].angle_of(edge) + frames[g].angle_of(edge);
      turn += wrap_quarter(theta[g] - transported);
      const Index next = k + 1 < end ? k + 1 : begin;
      const Eigen::Vector3d w = surface.positions[surface.ring_vertices[next]] - surface.positions[v];
      angle_sum += std::atan2(edge.cross(w).norm(), edge.dot(w));
    }
    const double defect = 2.0 * fabcore::pi - angle_sum;
    const int index = static_cast<int>(std::lround((turn + defect) / quarter));
    if (index != 0) found.push_back({v, index});
  }
  return found;
}

// Face directions from their fourth powers, then the vertex crosses and the singularities.
CrossField extract_cross_field(const TriangleSurface& surface, const std::vector<FaceFrame>& frames,
                               const BoundaryConstraints& constraints, const std::vector<Complex>& power) {
  const std::size_t face_count = surface.num_faces();
  CrossField field;
  field.face_direction.resize(face_count);
  field.face_normal.resize(face_count);
  field.face_fixed = constraints.fixed;
  std::vector<double> theta(face_count);
  for (Index f = 0; f < face_count; ++f) {
    const Complex u = power[f];
    theta[f] = std::abs(u) > 0.0 ? std::arg(u) / 4.0 : 0.0;
    field.face_direction[f] = std::cos(theta[f]) * frames[f].e1 + std::sin(theta[f]) * frames[f].e2;
    field.face_normal[f] = frames[f].normal;
  }
  vertex_crosses(surface, field);
  field.singularities = singularities(surface, frames, theta);
  return field;
}

// Singularities of opposite sign closer than `reach`, matched greedily from the closest
// (positions in the list): a field that follows noisy curvature directions makes such
// pairs a few faces apart.
std::vector<std::pair<std::size_t, std::size_t>> close_pairs(const TriangleSurface& surface,
                                                 const std::vector<Singularity>& singularities, double reach) {
  struct Candidate {
    double distance;
    std::size_t a, b;
  };
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < singularities.size(); ++i)
    for (std::size_t j = i + 1; j < singularities.size(); ++j) {
      if (singularities[i].index * singularities[j].index >= 0) continue;
      const double d = (surface.positions[singularities[i].vertex] - surface.positions[singularities[j].vertex]).norm();
      if (d < reach) candidates.push_back({d, i, j});
    }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.distance < y.distance || (x.distance == y.distance && (x.a < y.a || (x.a == y.a && x.b < y.b)));
  });
  std::vector<std::uint8_t> used(singularities.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const Candidate& c : candidates) {
    if (used[c.a] || used[c.b]) continue;
    used[c.a] = used[c.b] = 1;
    pairs.emplace_back(c.a, c.b);
  }
  return pairs;
}

// Merges each close pair into one singularity of their summed index at the one with the
// larger index magnitude (none when they cancel), until no close pair is left. The index
// sum is kept; the result is in vertex order. Returns the number of pairs merged.
std::size_t merge_close_pairs(const TriangleSurface& surface, std::vector<Singularity>& singularities, double reach) {
  std::size_t merged = 0;
  for (;;) {
    const std::vector<std::pair<std::size_t, std::size_t>> pairs = close_pairs(surface, singularities, reach);
    if (pairs.empty()) break;
    std::vector<std::uint8_t> gone(singularities.size(), 0);
    std::vector<Singularity> kept;
    for (const auto& [a, b] : pairs) {
      gone[a] = gone[b] = 1;
      const Singularity& x = singularities[a];
      const Singularity& y = singularities[b];
      const int sum = x.index + y.index;
      const bool keep_x = std::abs(x.index) > std::abs(y.index) || (std::abs(x.index) == std::abs(y.index) && x.vertex < y.vertex);
      if (sum != 0) kept.push_back({keep_x ? x.vertex : y.vertex, sum});
    }
    for (std::size_t i = 0; i < singularities.size(); ++i)
      if (!gone[i]) kept.push_back(singularities[i]);
    std::sort(kept.begin(), kept.end(), [](const Singularity& x, const Singularity& y) { return x.vertex < y.vertex; });
    singularities = std::move(kept);
    merged += pairs.size();
  }
  return merged;
}

// Drops the curvature alignment of the faces within `reach` of vertex v (connected to its
// fan), so that smoothness decides the field there.
void release_alignment(const TriangleSurface& surface, const std::vector<FaceFrame>& frames, Index v, double reach,
                       std::vector<double>& multiplier) {
  const Eigen::Vector3d& centre = surface.positions[v];
  std::vector<Index> queue;
  for (Index k = surface.ring_offsets[v]; k < surface.ring_offsets[v + 1]; ++k)
    if (surface.ring_faces[k] != invalid_index) {
      queue.push_back(surface.ring_faces[k]);
    }
  std::vector<Index> seen(queue);
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const Index f = queue[k];
    multiplier[f] = 0.0;
    for (int i = 0; i < 3; ++i) {
      const Index e = surface.face_edges[f][i];
      const Index g = surface.edge_faces[e][0] == f ? surface.edge_faces[e][1] : surface.edge_faces[e][0];
      if (g == invalid_index || (frames[g].centroid - centre).norm() > reach) continue;
      if (std::find(seen.begin(), seen.end(), g) != seen.end()) continue;
      seen.push_back(g);
      queue.push_back(g);
    }
  }
}

}  // namespace

int CrossField::index_sum() const {
  int sum = 0;
  for (const Singularity& s : singularities) sum += s.index;
  return sum;
}

double cross_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d pa = a - a.dot(normal) * normal;
  const Eigen::Vector3d pb = b - b.dot(normal) * normal;
  const double angle = std::atan2(normal.dot(pa.cross(pb)), pa.dot(pb));
  return std::abs(wrap_quarter(angle));
}

Eigen::Vector3d closest_cross_direction(const Eigen::Vector3d& direction, const Eigen::Vector3d& normal,
                                        const Eigen::Vector3d& target) {
  const Eigen::Vector3d quarter_turn = normal.cross(direction);
  const Eigen::Vector3d candidates[4] = {direction, quarter_turn, -direction, -quarter_turn};
  int best = 0;
  for (int d = 1; d < 4; ++d)
    if (candidates[d].dot(target) > candidates[best].dot(target)) best = d;
  return candidates[best];
}

CrossField compute_cross_field(const TriangleSurface& surface, const Curvature& curvature, const FieldOptions& options) {
  if (curvature.face_anisotropy.size() != surface.num_faces())
    throw fabcore::InputError("cross-field: the curvature has " + std::to_string(curvature.face_anisotropy.size()) +
                              " faces but the surface has " + std::to_string(surface.num_faces()));
  const std::vector<FaceFrame> frames = face_frames(surface);
  const BoundaryConstraints constraints = boundary_constraints(surface, frames, options);
  std::vector<double> multiplier(surface.num_faces(), 1.0);
  PowerSolver solver;
  CrossField field = extract_cross_field(
      surface, frames, constraints,
      solver.solve(assemble_power_system(surface, curvature, frames, constraints, options, multiplier), frames, constraints));
  const std::size_t initial = field.singularities.size();
  std::size_t cancelled = 0;
  const double reach = options.cancel_distance * curvature.radius;
  for (int round = 0; round < options.cancel_rounds && reach > 0.0; ++round) {
    const std::vector<std::pair<std::size_t, std::size_t>> pairs = close_pairs(surface, field.singularities, reach);
    if (pairs.empty()) break;
    for (const auto& [a, b] : pairs)
      for (std::size_t i : {a, b}) release_alignment(surface, frames, field.singularities[i].vertex, reach, multiplier);
    field = extract_cross_field(
        surface, frames, constraints,
        solver.solve(assemble_power_system(surface, curvature, frames, constraints, options, multiplier), frames,
                     constraints));
    cancelled += pairs.size();
  }
  field.initial_singularities = initial;
  field.released_pairs = cancelled;
  // Pairs the smoother field still has come from the surface's own noise (curvature spikes
  // of opposite sign a few faces apart); they are merged.
  if (reach > 0.0) field.merged_pairs = merge_close_pairs(surface, field.singularities, reach);
  return field;
}

}  // namespace devfab
