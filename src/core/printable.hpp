#pragma once
// User-provided text made safe to echo: a name with an ESC in it must not
// drive the terminal, a NUL must not cut a message, and a value quoted from
// a file must stay short.
#include <cstddef>
#include <string>
#include <string_view>

namespace mpsoil {

// For a name or value inside a message: control characters, DEL and bytes
// that are not valid UTF-8 (or encode a C1 control) become \xNN, and
// anything past `max_chars` characters is cut with "...".
std::string printable(std::string_view text, std::size_t max_chars = 80);

// For a whole message on its way to the terminal: the same escapes, but line
// breaks and tabs kept and nothing cut.
std::string terminal_safe(std::string_view text);

// The rule both share.
std::string escaped(std::string_view text, std::size_t max_chars, bool keep_line_breaks);

}  // namespace mpsoil
