// Downstream consumer: builds a unit cube with fabcore, checks its measures, and prints
// the versions of the halves it was linked with. Exit status 0 only if the numbers hold.
#include <fabcore/halfedge_mesh.h>
#include <fabcore/kd_tree.h>
#include <fabcore/sparse_cholesky.h>
#ifdef WITH_BIOFAB
#include <biofab/version.h>
#endif
#ifdef WITH_DEVFAB
#include <devfab/version.h>
#endif

#include <cmath>
#include <cstdio>

int main() {
  fabcore::MeshData cube;
  for (int i = 0; i < 8; ++i)
    cube.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // Outward-oriented quads of the unit cube.
  cube.add_face({0, 2, 3, 1});
  cube.add_face({4, 5, 7, 6});
  cube.add_face({0, 1, 5, 4});
  cube.add_face({2, 6, 7, 3});
  cube.add_face({0, 4, 6, 2});
  cube.add_face({1, 3, 7, 5});
  const auto mesh = fabcore::HalfedgeMesh::from_data(cube);
  const double area = fabcore::surface_area(mesh);
  const double volume = fabcore::signed_volume(mesh);
  const long chi = fabcore::euler_characteristic(mesh);

  const fabcore::KdTree tree(cube.positions);
  const auto nearest = tree.knn(Eigen::Vector3d(0.9, 0.1, 0.1), 1);

  fabcore::SparseMatrix matrix(2, 2);
  matrix.insert(0, 0) = 2.0;
  matrix.insert(1, 0) = 1.0;
  matrix.insert(0, 1) = 1.0;
  matrix.insert(1, 1) = 2.0;
  fabcore::SparseCholesky cholesky;
  cholesky.compute(matrix);
  const Eigen::VectorXd x = cholesky.solve(Eigen::Vector2d(3.0, 3.0));

  std::printf("fabcore: cube area %g volume %g chi %ld nearest %u solve %g %g\n", area, volume,
              chi, nearest.at(0).index, x[0], x[1]);
#ifdef WITH_BIOFAB
  std::printf("biofab %s\n", biofab::version().c_str());
#endif
#ifdef WITH_DEVFAB
  std::printf("devfab %s\n", devfab::version().c_str());
#endif
  const bool ok = std::abs(area - 6.0) < 1e-12 && std::abs(volume - 1.0) < 1e-12 && chi == 2 &&
                  nearest.at(0).index == 1 && std::abs(x[0] - 1.0) < 1e-12 &&
                  std::abs(x[1] - 1.0) < 1e-12;
  return ok ? 0 : 1;
}
