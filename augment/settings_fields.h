// Settings declared once: a settings struct's keys as one table of fields (its name, the member it
// sets and a line of documentation; the default is the struct's own member initializer). The
// table drives the scene reader and its unknown-key check, the run writer and reader, and the
// settings reference (docs/settings.md, checked against the tables by a test).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "augment/json_reader.h"

namespace augment {

template <class S>
struct Field {
  using Member = std::variant<double S::*, int S::*, Eigen::Vector3d S::*>;
  const char* name;
  Member member;
  const char* doc;
  // False for keys added after the run format's first version: an older run may lack them (its
  // reader then keeps the struct's default).
  bool in_every_run = true;
};

template <class S>
std::vector<std::string> fieldNames(std::span<const Field<S>> fields) {
  std::vector<std::string> names;
  for (const Field<S>& f : fields) names.emplace_back(f.name);
  return names;
}

// A scene section: only the table's keys (and `others`, which the caller reads), each optional.
template <class S>
void readFields(const JsonReader& j, S& s, std::span<const Field<S>> fields,
                const std::vector<std::string>& others = {}) {
  std::vector<std::string> keys = others;
  for (const std::string& name : fieldNames(fields)) keys.push_back(name);
  j.allowOnly(keys);
  for (const Field<S>& f : fields) {
    std::visit([&](auto member) { j.read(f.name, s.*member); }, f.member);
  }
}

// A run's copy of a section: every key the run format always had is required.
template <class S>
void readRunFields(const JsonReader& j, S& s, std::span<const Field<S>> fields) {
  for (const Field<S>& f : fields) {
    if (!f.in_every_run && !j.has(f.name)) continue;
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(s.*member)>;
          const JsonReader v = j.at(f.name);
          if constexpr (std::is_same_v<T, double>) {
            s.*member = v.number();
          } else if constexpr (std::is_same_v<T, int>) {
            s.*member = v.integer();
          } else {
            s.*member = v.vec3();
          }
        },
        f.member);
  }
}

template <class S>
nlohmann::json fieldsJson(const S& s, std::span<const Field<S>> fields) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field<S>& f : fields) {
    std::visit(
        [&](auto member) {
          const auto& value = s.*member;
          if constexpr (std::is_same_v<std::decay_t<decltype(value)>, Eigen::Vector3d>) {
            j[f.name] = {value.x(), value.y(), value.z()};
          } else {
            j[f.name] = value;
          }
        },
        f.member);
  }
  return j;
}

// The reference table's rows: "| `section.key` | default | doc |", the default from S{}.
template <class S>
std::string fieldsMarkdown(const std::string& section, std::span<const Field<S>> fields) {
  const S defaults{};
  const nlohmann::json values = fieldsJson(defaults, fields);
  std::string rows;
  for (const Field<S>& f : fields) {
    rows +=
        "| `" + section + "." + f.name + "` | " + values.at(f.name).dump() + " | " + f.doc + " |\n";
  }
  return rows;
}

}  // namespace augment
