// Mesh readers and writers: OBJ (with vt and o/g groups), OFF, PLY (ASCII and binary
// little-endian, with extra per-vertex properties). Errors are fabcore::InputError naming
// the file, the line (or byte offset for binary PLY) and what was wrong. Writers write a
// temporary file next to the target and rename it, so a crash never leaves half a file.
#pragma once

#include "fabcore/mesh_data.h"

#include <string>

namespace fabcore {

enum class MeshFormat { Obj, Off, PlyAscii, PlyBinary };

// Reads the file; the format is chosen from the extension (.obj, .off, .ply).
MeshData read_mesh(const std::string& path);

// Writes the file; with no format the extension decides (.ply writes binary).
void write_mesh(const std::string& path, const MeshData& mesh);
void write_mesh(const std::string& path, const MeshData& mesh, MeshFormat format);

// Writes `contents` to `path` atomically (temporary file in the same folder, then rename).
// Every writer of the toolkit (CSV, JSON, SVG) goes through it.
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace fabcore
