// Mesh readers and writers: OBJ (with vt and o/g groups), OFF, PLY (ASCII and binary
// little-endian, with extra per-vertex properties). Errors are fabcore::InputError naming
// the file, the line (or byte offset for binary PLY) and what was wrong. Writers write a
// temporary file next to the target and rename it, so a crash never leaves half a file.
#pragma once

#include "fabcore/mesh_data.h"

#include <string>

namespace fabcore {

enum class MeshFormat { Obj, Off, PlyAscii, PlyBinary };

// Reads the file; the format is chosen from the extension (.obj, .off, .ply, any case).
// OBJ gives positions, polygons, `vt` texture coordinates and `o` / `g` groups (faces before
// the first group go to a group "default"; corners without `vt` get invalid_index in
// face_texcoords). OFF gives positions and polygons. PLY (ascii, binary_little_endian,
// binary_big_endian) gives positions, polygons of the `face` element and every other
// scalar vertex property in vertex_properties, kept as uchar -> UInt8, char / short /
// ushort / int -> Int32, float -> Float32 (read as float, also in ASCII), uint / double ->
// Float64. A PLY file without a face element is a point cloud (face_offsets empty).
// Throws InputError naming the file and the line (text) or byte offset (binary PLY).
MeshData read_mesh(const std::string& path);

// Writes the file; with no format the extension decides (.ply writes binary).
// Positions are written so that they read back exactly (shortest round-trip decimals in
// text, doubles in PLY). OBJ writes `vt` / `f v/vt` when texcoords are present and `g`
// lines for face_groups; OFF writes positions and polygons only; PLY writes positions,
// polygons (no face element for a point cloud) and vertex_properties in their declared
// types. Throws InputError naming the path if the mesh is inconsistent (index out of
// range, a face with fewer than 3 vertices, a non-finite position, a property value its
// type cannot hold) or the file cannot be written; an existing file is then untouched.
void write_mesh(const std::string& path, const MeshData& mesh);
void write_mesh(const std::string& path, const MeshData& mesh, MeshFormat format);

// Writes `contents` to `path` atomically (temporary file `path.tmp.<pid>.<n>.<t>` in the
// same folder, then rename). Every writer of the toolkit (CSV, JSON, SVG) goes through it.
// On failure the temporary is removed, an existing `path` is left as it was, and an
// InputError names the path and the reason.
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace fabcore
