#pragma once
// Reading a user's input file safely. Every file that mpsoil reads on a
// user's behalf (scenario, study, mesh, measured curve, material) comes
// through read_input_file: it is opened only when it is a regular file (a
// FIFO, a device, a socket or a folder is refused before it is opened, so
// that /dev/zero or a named pipe can neither hang nor fill the memory), only
// up to a size limit per kind of input, and it is read with that bound, so a
// file that grows while it is read is refused too. The limits are documented
// in `mpsoil --help` and can be raised with --input-limit KIND=SIZE.
//
// Messages name the file and what is wrong with it; they never quote its
// content (a mistyped path may point at a file that is nobody's business).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace mpsoil {

enum class InputKind { Scenario, Mesh, Curve };

struct InputKindInfo {
  InputKind kind;
  std::string_view name;  // as in --input-limit NAME=SIZE
  std::string_view what;  // "scenario file": the noun used in messages
  std::uintmax_t default_limit_bytes;
};

// Every kind with its default limit (scenario, study and UCT files share the
// scenario limit: they are the same TOML documents).
std::span<const InputKindInfo> input_kinds();
const InputKindInfo& input_kind_info(InputKind kind);

// The limit in force, and its override (the CLI's --input-limit).
std::uintmax_t input_limit(InputKind kind);
void set_input_limit(InputKind kind, std::uintmax_t bytes);
// "mesh=4GiB" -> sets that limit; throws InputError naming the allowed kinds
// and the size format otherwise.
void set_input_limit_from_text(std::string_view assignment);

// The whole file as bytes, or InputError ("FILE: the mesh file is a named
// pipe (FIFO), not a regular file ..."). `what` overrides the kind's noun
// ("UCT file", "study file") when given.
std::string read_input_file(const std::filesystem::path& path, InputKind kind, std::string_view what = {});

}  // namespace mpsoil
