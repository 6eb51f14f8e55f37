// fabcore-info MESH [MESH...]: reads each mesh, prints its validation report and, when it
// is a valid manifold, its measures (area, volume, bounding box, Euler characteristic,
// genus, boundary loops, components). The core demo, and a quick check of a mesh a user
// is about to give to devfab. Exit status 2 if a file cannot be read or is not a manifold.
#include "fabcore/error.h"
#include "fabcore/halfedge_mesh.h"
#include "fabcore/mesh_io.h"

#include <cstdio>
#include <cstring>
#include <string>

namespace {

int describe(const std::string& path) {
  const fabcore::MeshData data = fabcore::read_mesh(path);
  std::printf("%s: %zu vertices, %zu faces\n", path.c_str(), data.num_vertices(), data.num_faces());
  const fabcore::MeshReport report = fabcore::validate_mesh(data);
  if (!report.is_valid_manifold()) {
    std::printf("%s", report.summary().c_str());
    std::fprintf(stderr, "%s: not an oriented manifold mesh (see the report above)\n", path.c_str());
    return 2;
  }
  const auto mesh = fabcore::HalfedgeMesh::from_data(data);
  const auto box = fabcore::bounding_box(mesh.positions());
  std::vector<fabcore::Index> component;
  const std::size_t components = fabcore::connected_components(mesh, &component);
  const std::size_t loops = fabcore::boundary_loop_count(mesh);
  std::printf("  bounding box    [%g %g %g] - [%g %g %g], diagonal %g\n", box.min.x(), box.min.y(),
              box.min.z(), box.max.x(), box.max.y(), box.max.z(), box.diagonal());
  std::printf("  surface area    %.10g\n", fabcore::surface_area(mesh));
  if (loops == 0) std::printf("  volume          %.10g\n", fabcore::signed_volume(mesh));
  std::printf("  euler char.     %ld\n", fabcore::euler_characteristic(mesh));
  std::printf("  boundary loops  %zu\n", loops);
  std::printf("  components      %zu\n", components);
  if (components == 1) std::printf("  genus           %ld\n", fabcore::genus(mesh));
  if (!report.isolated_vertices.empty())
    std::printf("  isolated verts  %zu\n", report.isolated_vertices.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::printf("fabcore-info %s\n", FABCORE_VERSION);
    return 0;
  }
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::printf("usage: fabcore-info MESH [MESH...]\n"
                "       fabcore-info --help | --version\n"
                "Reads OBJ, OFF or PLY meshes and prints their validation report and measures.\n");
    return argc < 2 ? 2 : 0;
  }
  int status = 0;
  for (int i = 1; i < argc; ++i) {
    try {
      const int result = describe(argv[i]);
      if (result != 0) status = result;
    } catch (const fabcore::Error& error) {
      std::fprintf(stderr, "fabcore-info: %s\n", error.what());
      return fabcore::exit_status(error);
    }
  }
  return status;
}
