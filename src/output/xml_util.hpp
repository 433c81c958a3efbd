#pragma once
// The little XML the output module needs: escaping attribute values we write,
// and reading the attributes of the flat elements of a PVD file we wrote
// earlier (restart). Not a general XML parser, and not meant to be one.
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace mpsoil {

// Escapes & < > " ' for use inside a double-quoted attribute value.
std::string xml_escape(std::string_view text);

// Inverse of xml_escape, also decoding numeric references (&#NN; &#xNN;).
// Returns nullopt on a malformed or unknown entity.
std::optional<std::string> xml_unescape(std::string_view text);

// Parses `name="value"` / `name='value'` pairs of one start tag's inside,
// i.e. the text between the element name and the closing `>` or `/>`.
// Values are unescaped. Returns nullopt on malformed input.
std::optional<std::map<std::string, std::string, std::less<>>> parse_xml_attributes(std::string_view tag_body);

}  // namespace mpsoil
