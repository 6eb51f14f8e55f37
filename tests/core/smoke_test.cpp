#include "fabcore/mesh_data.h"
#include <gtest/gtest.h>
TEST(MeshData, AddFaceBuildsOffsets) {
  fabcore::MeshData data;
  data.add_face({0, 1, 2});
  data.add_face({0, 2, 3, 4});
  ASSERT_EQ(data.num_faces(), 2u);
  EXPECT_EQ(data.face_size(1), 4u);
}
