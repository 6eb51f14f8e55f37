// libFuzzer target of the PLY reader (ASCII, binary little and big endian): every input is
// the bytes of a .ply file, read as read_mesh reads them. A bad file must end in a
// fabcore::InputError naming the file; a file that reads must give a consistent mesh
// (fuzz_support.h).
#include "fuzz_support.h"
#include "mesh_io_internal.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fab_fuzz::read_and_check(data, size, "fuzz.ply", fabcore::mesh_io_internal::read_ply);
  return 0;
}
