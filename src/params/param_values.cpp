#include "params/param_values.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace mpsoil::params {

void ParamValues::set(const std::string& key, Value v, SourceLocation where, bool defaulted) {
  values_[key] = Entry{std::move(v), std::move(where), defaulted};
}

bool ParamValues::is_default(const std::string& key) const {
  auto it = values_.find(key);
  return it != values_.end() && it->second.defaulted;
}

const Value& ParamValues::get(const std::string& key) const {
  auto it = values_.find(key);
  // A missing key here is a programming error: the schema guarantees every
  // declared key has a value after parsing.
  if (it == values_.end()) throw std::logic_error(fmt::format("parameter '{}' was not declared or not parsed", key));
  return it->second.value;
}

const SourceLocation& ParamValues::where(const std::string& key) const {
  auto it = values_.find(key);
  return it == values_.end() ? table_where_ : it->second.where;
}

namespace {
template <class T>
const T& as(const ParamValues& pv, const std::string& key) {
  const Value& v = pv.get(key);
  if (const T* p = std::get_if<T>(&v)) return *p;
  throw std::logic_error(fmt::format("parameter '{}' read with the wrong type", key));
}
}  // namespace

double ParamValues::real(const std::string& key) const { return as<double>(*this, key); }
long long ParamValues::integer(const std::string& key) const { return as<long long>(*this, key); }
bool ParamValues::boolean(const std::string& key) const { return as<bool>(*this, key); }
const std::string& ParamValues::string(const std::string& key) const { return as<std::string>(*this, key); }
const std::vector<double>& ParamValues::vector(const std::string& key) const {
  return as<std::vector<double>>(*this, key);
}
const std::vector<std::string>& ParamValues::list(const std::string& key) const {
  return as<std::vector<std::string>>(*this, key);
}

const TableRows& ParamValues::table_rows(const std::string& key) const { return as<TableRows>(*this, key); }

std::vector<std::string> ParamValues::keys() const {
  std::vector<std::string> k;
  if (schema_) {
    for (const auto& p : schema_->params)
      if (has(p.key)) k.push_back(p.key);
  } else {
    for (const auto& [key, e] : values_) k.push_back(key);
  }
  return k;
}

const ParamValues& section(const Sections& sections, std::string_view name) {
  for (const auto& [n, v] : sections)
    if (n == name) return v;
  throw std::logic_error("section [" + std::string(name) + "] was not parsed");
}

}  // namespace mpsoil::params
