// The one map between the enums and the names scene files, `info` and the
// JSON summaries spell them with: one table per enum, in the order the
// error messages list the choices. parse_kernel, kernel_name and the other
// per-enum functions the headers declare are these, for one enum each.
#pragma once

#include "revsph/eos.hpp"
#include "revsph/integrator.hpp"
#include "revsph/kernels.hpp"
#include "revsph/lattice.hpp"
#include "revsph/scene.hpp"

#include <span>
#include <string>
#include <string_view>

namespace revsph {

template <class Enum>
struct NamedValue {
  Enum value;
  std::string_view name;
};

// The table of an enum (names.cpp).
template <class Enum>
std::span<const NamedValue<Enum>> names_of();
template <> std::span<const NamedValue<KernelType>> names_of<KernelType>();
template <> std::span<const NamedValue<DensityMethod>> names_of<DensityMethod>();
template <> std::span<const NamedValue<EosType>> names_of<EosType>();
template <> std::span<const NamedValue<IntegratorType>> names_of<IntegratorType>();
template <> std::span<const NamedValue<Width>> names_of<Width>();
template <> std::span<const NamedValue<InitialVelocity>> names_of<InitialVelocity>();
template <> std::span<const NamedValue<TerrainShape>> names_of<TerrainShape>();

template <class Enum>
bool parse_name(std::string_view text, Enum& value) {
  for (const auto& entry : names_of<Enum>()) {
    if (text == entry.name) {
      value = entry.value;
      return true;
    }
  }
  return false;
}

// The name of a value ("?" for one the table lacks).
template <class Enum>
std::string name_of(Enum value) {
  for (const auto& entry : names_of<Enum>()) {
    if (entry.value == value) return std::string(entry.name);
  }
  return "?";
}

// Every name, comma-separated: the choices an error message lists.
template <class Enum>
std::string choices_of() {
  std::string out;
  for (const auto& entry : names_of<Enum>()) out += (out.empty() ? "" : ", ") + std::string(entry.name);
  return out;
}

// The fields a run's picture can show (output.picture).
bool is_picture_field(const std::string& field);
std::string picture_fields(); // "speed, rho, P, kind, w, u_minus_U"

} // namespace revsph
