#pragma once
// STL reader, ASCII and binary. The format is decided by the content, never
// by the file name:
//   * binary when the file is at least 84 bytes long and its size is exactly
//     84 + 50·count, count being the little-endian uint32 at byte 80 (so a
//     binary file whose 80-byte header happens to start with "solid", as some
//     CAD exporters write it, is still read as binary);
//   * otherwise ASCII when it starts with the keyword "solid" and holds no
//     control bytes;
//   * anything else is an error that says which of the two it resembles and
//     why it is neither (a binary size that does not match its declared
//     count: truncated or a count that lies; text that does not start with
//     "solid"; an empty file).
// Nothing is allocated from a declared count before it has been checked
// against the file size. Coordinates are returned as read (non-finite values
// included: geometry/mesh_check reports them with their location).
// Every problem is an InputError naming the file, and for ASCII the line.
#include <filesystem>
#include <string>
#include <string_view>

#include "geometry/triangle_mesh.hpp"

namespace mpsoil {

// Reads through read_input_file (a regular file within the mesh limit, 2 GiB
// by default: a binary STL of about 43 million triangles).
TriangleSoup read_stl(const std::filesystem::path& path);

// The same on bytes in memory; `name` is used in messages.
TriangleSoup parse_stl(std::string_view bytes, const std::string& name);

}  // namespace mpsoil
