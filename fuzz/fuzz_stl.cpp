// Fuzz target: the STL reader from bytes (geometry/stl_reader), followed by
// the mesh check every imported mesh goes through (geometry/mesh_check). An
// InputError is the expected answer to a broken file; any other exception, a
// crash, a hang, a leak or UB is a bug.
#include "core/error.hpp"
#include "fuzz_input.hpp"
#include "geometry/mesh_check.hpp"
#include "geometry/stl_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const mpsoil::TriangleSoup soup = mpsoil::parse_stl(mpsoil::fuzz::as_text(data, size), "fuzz.stl");
    const mpsoil::MeshCheck check = mpsoil::check_mesh(soup);
    (void)mpsoil::unusable_reason(check, false);
    (void)mpsoil::unusable_reason(check, true);
    for (std::size_t t = 0; t < soup.triangles.size() && t < 4; ++t) (void)soup.where(t);
  } catch (const mpsoil::InputError&) {
  }
  return 0;
}
