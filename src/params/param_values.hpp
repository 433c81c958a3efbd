#pragma once
// Values of one parameter table after parsing and validation: every key of
// the schema is present (given or default), converted to SI, and remembers
// where it came from so that later checks can point at the line.
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "params/param_spec.hpp"

namespace mpsoil::params {

class ParamValues {
 public:
  ParamValues() = default;
  explicit ParamValues(const Schema* schema) : schema_(schema) {}

  void set(const std::string& key, Value v, SourceLocation where, bool defaulted);

  bool has(const std::string& key) const { return values_.count(key) != 0; }
  bool is_default(const std::string& key) const;
  const Value& get(const std::string& key) const;
  const SourceLocation& where(const std::string& key) const;
  // Where the table itself was declared (for errors about the whole table).
  const SourceLocation& table_location() const { return table_where_; }
  void set_table_location(SourceLocation w) { table_where_ = std::move(w); }

  double real(const std::string& key) const;
  long long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;  // Choice and Text
  const std::vector<double>& vector(const std::string& key) const;
  const std::vector<std::string>& list(const std::string& key) const;
  const TableRows& table_rows(const std::string& key) const;

  const Schema* schema() const { return schema_; }
  // In declaration order, for listings.
  std::vector<std::string> keys() const;

 private:
  struct Entry {
    Value value;
    SourceLocation where;
    bool defaulted = false;
  };
  const Schema* schema_ = nullptr;
  std::map<std::string, Entry> values_;
  SourceLocation table_where_;
};

// Every section of a scenario, parsed, by name, in the order of the docs.
// The components that own a section (a scheme, the loop) read their values
// from here.
using Sections = std::vector<std::pair<std::string, ParamValues>>;
// The section `name`; a section that was never parsed is a bug (logic_error).
const ParamValues& section(const Sections& sections, std::string_view name);

}  // namespace mpsoil::params
