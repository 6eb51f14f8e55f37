// Procedural surfaces (see procedural.h).
#include "devfab/procedural.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"

#include <cmath>
#include <map>
#include <string>

namespace devfab {
namespace {

using fabcore::Index;
using fabcore::pi;

// Whether the last row of offset rows joins back to the first (a tube closed around).
enum class Rows { open, closed };

// Rows of `around` vertices, row j turned by half a step when j is odd, joined into
// triangles; Rows::closed joins the last row back to the first (needs an even row count).
void add_offset_rows(fabcore::MeshData& mesh, Index first, int around, int rows, Rows closure) {
  const int row_pairs = closure == Rows::closed ? rows : rows - 1;
  auto id = [&](int row, int i) {
    return first + static_cast<Index>(((row % rows) * around) + ((i % around) + around) % around);
  };
  for (int j = 0; j < row_pairs; ++j) {
    const bool lower_offset = (j % 2) == 1;
    for (int i = 0; i < around; ++i) {
      if (!lower_offset) {
        mesh.add_face({id(j, i), id(j, i + 1), id(j + 1, i)});
        mesh.add_face({id(j + 1, i), id(j, i + 1), id(j + 1, i + 1)});
      } else {
        mesh.add_face({id(j, i), id(j, i + 1), id(j + 1, i + 1)});
        mesh.add_face({id(j, i), id(j + 1, i + 1), id(j + 1, i)});
      }
    }
  }
}

void require(bool condition, const std::string& message) {
  if (!condition) throw fabcore::InputError(message);
}

}  // namespace

fabcore::MeshData make_cone(double bottom_radius, double top_radius, double height, int around, int rings) {
  require(around >= 3 && rings >= 2, "cone/cylinder: need at least 3 vertices around and 2 rings");
  require(bottom_radius > 0 && top_radius > 0 && height > 0, "cone/cylinder: radii and height must be positive");
  fabcore::MeshData mesh;
  for (int j = 0; j < rings; ++j) {
    const double t = static_cast<double>(j) / (rings - 1);
    const double radius = bottom_radius + t * (top_radius - bottom_radius);
    for (int i = 0; i < around; ++i) {
      const double angle = 2.0 * pi * (i + 0.5 * (j % 2)) / around;
      mesh.positions.emplace_back(radius * std::cos(angle), radius * std::sin(angle), t * height);
    }
  }
  add_offset_rows(mesh, 0, around, rings, Rows::open);
  return mesh;
}

fabcore::MeshData make_cylinder(double radius, double height, int around, int rings) {
  return make_cone(radius, radius, height, around, rings);
}

fabcore::MeshData make_torus(double major, double minor, int around_major, int around_minor) {
  require(around_major >= 3 && around_minor >= 4 && around_minor % 2 == 0,
          "torus: need at least 3 vertices around the axis and an even count (>= 4) around the tube");
  require(major > minor && minor > 0, "torus: need major radius > minor radius > 0");
  fabcore::MeshData mesh;
  for (int j = 0; j < around_minor; ++j) {
    const double psi = 2.0 * pi * j / around_minor;
    for (int i = 0; i < around_major; ++i) {
      const double phi = 2.0 * pi * (i + 0.5 * (j % 2)) / around_major;
      const double ring = major + minor * std::cos(psi);
      mesh.positions.emplace_back(ring * std::cos(phi), ring * std::sin(phi), minor * std::sin(psi));
    }
  }
  add_offset_rows(mesh, 0, around_major, around_minor, Rows::closed);
  return mesh;
}

fabcore::MeshData make_torus_with_faces(std::size_t faces) {
  // R = 3, r = 1: the tube is about 3 times shorter around than the axis circle.
  const double minor_count = std::sqrt(static_cast<double>(faces) / 6.0);
  int around_minor = std::max(4, 2 * static_cast<int>(std::lround(minor_count / 2.0)));
  int around_major = std::max(3, static_cast<int>(std::lround(static_cast<double>(faces) / (2.0 * around_minor))));
  return make_torus(3.0, 1.0, around_major, around_minor);
}

fabcore::MeshData make_disk(double radius, int rings) {
  require(rings >= 1 && radius > 0, "disk: need a positive radius and at least one ring");
  fabcore::MeshData mesh;
  mesh.positions.emplace_back(0.0, 0.0, 0.0);
  std::vector<Index> ring_start{0};
  for (int k = 1; k <= rings; ++k) {
    ring_start.push_back(static_cast<Index>(mesh.positions.size()));
    const int count = 6 * k;
    for (int i = 0; i < count; ++i) {
      const double angle = 2.0 * pi * i / count;
      mesh.positions.emplace_back(radius * k / rings * std::cos(angle), radius * k / rings * std::sin(angle), 0.0);
    }
  }
  for (int i = 0; i < 6; ++i) mesh.add_face({0, ring_start[1] + static_cast<Index>(i), ring_start[1] + static_cast<Index>((i + 1) % 6)});
  for (int k = 2; k <= rings; ++k) {
    const int inner_count = 6 * (k - 1), outer_count = 6 * k;
    auto inner = [&](int a) { return ring_start[k - 1] + static_cast<Index>(a % inner_count); };
    auto outer = [&](int b) { return ring_start[k] + static_cast<Index>(b % outer_count); };
    int a = 0, b = 0;
    while (a < inner_count || b < outer_count) {
      const double next_inner = static_cast<double>(a + 1) / inner_count;
      const double next_outer = static_cast<double>(b + 1) / outer_count;
      if (b < outer_count && (a == inner_count || next_outer <= next_inner)) {
        mesh.add_face({inner(a), outer(b), outer(b + 1)});
        ++b;
      } else {
        mesh.add_face({inner(a), outer(b), inner(a + 1)});
        ++a;
      }
    }
  }
  return mesh;
}

fabcore::MeshData make_ellipsoid(double a, double b, double c, int subdivisions) {
  require(a > 0 && b > 0 && c > 0 && subdivisions >= 0, "ellipsoid: half-axes must be positive");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<Index, 3>> faces = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                             {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                             {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                             {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& p : points) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<Index, Index>, Index> midpoint;
    auto middle = [&](Index i, Index j) {
      const auto key = std::make_pair(std::min(i, j), std::max(i, j));
      auto found = midpoint.find(key);
      if (found != midpoint.end()) return found->second;
      points.push_back((points[i] + points[j]).normalized());
      const Index id = static_cast<Index>(points.size() - 1);
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<Index, 3>> refined;
    for (const auto& f : faces) {
      const Index ab = middle(f[0], f[1]), bc = middle(f[1], f[2]), ca = middle(f[2], f[0]);
      refined.push_back({f[0], ab, ca});
      refined.push_back({f[1], bc, ab});
      refined.push_back({f[2], ca, bc});
      refined.push_back({ab, bc, ca});
    }
    faces.swap(refined);
  }
  fabcore::MeshData mesh;
  for (const auto& p : points) mesh.positions.emplace_back(a * p.x(), b * p.y(), c * p.z());
  for (const auto& f : faces) mesh.add_face({f[0], f[1], f[2]});
  return mesh;
}

namespace {

// A grid of (columns + 1) x (rows + 1) vertices at point(i, j), row by row, its cells split
// by alternating diagonals.
template <class Point>
fabcore::MeshData grid(int columns, int rows, Point point) {
  fabcore::MeshData mesh;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i) mesh.positions.push_back(point(i, j));
  auto id = [columns](int i, int j) { return static_cast<Index>(j * (columns + 1) + i); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        mesh.add_face({a, b, c});
        mesh.add_face({a, c, d});
      } else {
        mesh.add_face({a, b, d});
        mesh.add_face({b, c, d});
      }
    }
  return mesh;
}

// Joins ring `inner` (count_inner vertices from first_inner, the i-th at angle
// (i + offset_inner) / count_inner turns) to the ring `outer` above it by walking both by
// angle, as make_disk does; both rings run counter-clockwise seen from +z and the faces
// face away from the axis.
void join_rings(fabcore::MeshData& mesh, Index first_inner, int count_inner, double offset_inner, Index first_outer,
                int count_outer, double offset_outer) {
  auto inner = [&](int a) { return first_inner + static_cast<Index>(a % count_inner); };
  auto outer = [&](int b) { return first_outer + static_cast<Index>(b % count_outer); };
  int a = 0, b = 0;
  while (a < count_inner || b < count_outer) {
    const double next_inner = (a + 1 + offset_inner) / count_inner;
    const double next_outer = (b + 1 + offset_outer) / count_outer;
    if (b < count_outer && (a == count_inner || next_outer <= next_inner)) {
      mesh.add_face({inner(a), outer(b + 1), outer(b)});
      ++b;
    } else {
      mesh.add_face({inner(a), inner(a + 1), outer(b)});
      ++a;
    }
  }
}

}  // namespace

fabcore::MeshData make_square(double side, int cells) {
  require(side > 0 && cells >= 1, "square: need a positive side and at least one cell");
  return grid(cells, cells, [&](int i, int j) { return Eigen::Vector3d(side * i / cells, side * j / cells, 0.0); });
}

fabcore::MeshData make_saddle(double side, double curvature, int cells) {
  require(side > 0 && cells >= 1, "saddle: need a positive side and at least one cell");
  return grid(cells, cells, [&](int i, int j) {
    const double x = side * (static_cast<double>(i) / cells - 0.5), y = side * (static_cast<double>(j) / cells - 0.5);
    return Eigen::Vector3d(x, y, 0.5 * curvature * (x * x - y * y));
  });
}

fabcore::MeshData make_helicoid_band(double inner, double outer, double pitch, double turns, int across, int along) {
  require(outer > inner && inner >= 0 && turns > 0 && across >= 2 && along >= 2,
          "helicoid band: need outer > inner >= 0, turns > 0 and at least 2 vertices each way");
  const double rise = pitch / (2.0 * pi);
  return grid(across - 1, along - 1, [&](int i, int j) {
    const double u = inner + (outer - inner) * i / (across - 1);
    const double v = 2.0 * pi * turns * j / (along - 1);
    return Eigen::Vector3d(u * std::cos(v), u * std::sin(v), rise * v);
  });
}

fabcore::MeshData make_capsule(double radius, double length, double spacing) {
  require(radius > 0 && length >= 0 && spacing > 0 && spacing < radius, "capsule: need radius > spacing > 0 and length >= 0");
  // The profile from the bottom pole to the top one, by arc length s.
  const double cap = 0.5 * pi * radius;
  const double total = 2.0 * cap + length;
  const int segments = std::max(4, static_cast<int>(std::lround(total / spacing)));
  auto profile = [&](double s) {
    if (s < cap) {
      const double angle = s / radius;  // from the bottom pole
      return Eigen::Vector2d(radius * std::sin(angle), -0.5 * length - radius * std::cos(angle));
    }
    if (s > cap + length) {
      const double angle = (total - s) / radius;
      return Eigen::Vector2d(radius * std::sin(angle), 0.5 * length + radius * std::cos(angle));
    }
    return Eigen::Vector2d(radius, s - cap - 0.5 * length);
  };
  fabcore::MeshData mesh;
  mesh.positions.emplace_back(0.0, 0.0, -0.5 * length - radius);
  Index previous_first = 0;
  int previous_count = 1;
  double previous_offset = 0.0;
  for (int k = 1; k < segments; ++k) {
    const Eigen::Vector2d p = profile(total * k / segments);
    const int count = std::max(3, static_cast<int>(std::lround(2.0 * pi * p.x() / (total / segments))));
    const double offset = 0.5 * (k % 2);
    const Index first = static_cast<Index>(mesh.positions.size());
    for (int i = 0; i < count; ++i) {
      const double angle = 2.0 * pi * (i + offset) / count;
      mesh.positions.emplace_back(p.x() * std::cos(angle), p.x() * std::sin(angle), p.y());
    }
    if (previous_count == 1) {
      for (int i = 0; i < count; ++i)
        mesh.add_face({0, first + static_cast<Index>((i + 1) % count), first + static_cast<Index>(i)});
    } else {
      join_rings(mesh, previous_first, previous_count, previous_offset, first, count, offset);
    }
    previous_first = first;
    previous_count = count;
    previous_offset = offset;
  }
  const Index top = static_cast<Index>(mesh.positions.size());
  mesh.positions.emplace_back(0.0, 0.0, 0.5 * length + radius);
  for (int i = 0; i < previous_count; ++i)
    mesh.add_face({previous_first + static_cast<Index>(i), previous_first + static_cast<Index>((i + 1) % previous_count), top});
  return mesh;
}

}  // namespace devfab
