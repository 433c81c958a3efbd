#pragma once
// One output frame as a VTK XML UnstructuredGrid (.vtu) file.
//
// Layout, chosen so ParaView/VTK read it natively and fast:
//  * format="appended", encoding="raw": every array is raw binary after one
//    `_` marker at the end of the file, so writing is a straight memory dump
//    (no base64, no compression) and reading needs no decoding either.
//  * header_type="UInt64": each binary block is preceded by its byte count as
//    a UInt64, so blocks over 4 GiB (tens of millions of particles) work.
//  * byte_order is the host's (LittleEndian on every machine we run on): the
//    data is copied from memory unchanged and VTK swaps if it must.
//  * One VTK_VERTEX cell per particle (connectivity/offsets Int64, types
//    UInt8), so filters that need cells (Glyph, Threshold) work directly.
//  * FieldData "TimeValue" (Float64, 1 tuple) holds the physical time, so a
//    single .vtu opened without its .pvd still knows its time.
//  * Points Float64 x,y,z (z = 0 in 2-D).
//  * Point data: velocity (3 comp.), pressure, number_density (Float64),
//    material (UInt16), role (UInt8: 0 fluid, 1 wall, 2 dummy), id (UInt32),
//    body (UInt16), then the caller's extra fields in the order given.
//
// The file is written through AtomicFileWriter, so a reader never sees a
// half frame under the final name.
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

namespace mpsoil {

class ParticleSet;

// A caller-supplied per-particle array (shear rate, viscosity, state, ...).
// `values` holds `components` doubles per particle, particle-major
// (p0c0, p0c1, ..., p1c0, ...), in the ParticleSet's current order; it must
// stay valid during the write.
struct PointField {
  std::string name;
  int components = 1;
  std::span<const double> values;
};

// Writes `particles` at physical time `time` [s] to `path`. Returns the file
// size in bytes. Throws std::invalid_argument for inconsistent input (field
// of wrong size, duplicate or empty name, non-finite time) and
// RuntimeFailure for I/O errors; in either case `path` is left as it was.
std::size_t write_vtu(const std::filesystem::path& path, const ParticleSet& particles, double time,
                      std::span<const PointField> extra = {});

}  // namespace mpsoil
