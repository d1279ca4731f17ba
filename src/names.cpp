#include "revsph/names.hpp"

namespace revsph {

namespace {

constexpr NamedValue<KernelType> kernel_names[] = {{KernelType::wendland_c2, "wendland_c2"},
                                                   {KernelType::cubic_spline, "cubic_spline"}};
constexpr NamedValue<DensityMethod> density_method_names[] = {{DensityMethod::summation, "summation"},
                                                              {DensityMethod::continuity, "continuity"}};
constexpr NamedValue<EosType> eos_names[] = {
    {EosType::liquid, "liquid"}, {EosType::ideal_gas, "ideal_gas"}, {EosType::isothermal, "isothermal"}};
constexpr NamedValue<IntegratorType> integrator_names[] = {
    {IntegratorType::leapfrog, "leapfrog"}, {IntegratorType::yoshida4, "yoshida4"}, {IntegratorType::kahan_li6, "kahan_li6"}};
// float64 is spelled "double" in scene files, info and snapshots.
constexpr NamedValue<Width> width_names[] = {{Width::int32, "int32"},           {Width::int64, "int64"},
                                             {Width::int128, "int128"},         {Width::checked128, "checked128"},
                                             {Width::float64, "double"},        {Width::double_double, "double_double"}};
constexpr NamedValue<InitialVelocity> initial_velocity_names[] = {{InitialVelocity::rest, "rest"},
                                                                  {InitialVelocity::uniform, "uniform"},
                                                                  {InitialVelocity::taylor_green, "taylor_green"},
                                                                  {InitialVelocity::random, "random"},
                                                                  {InitialVelocity::sound_wave, "sound_wave"}};

constexpr NamedValue<TerrainShape> terrain_shape_names[] = {{TerrainShape::agnesi, "agnesi"},
                                                            {TerrainShape::gaussian, "gaussian"},
                                                            {TerrainShape::ripples, "ripples"},
                                                            {TerrainShape::table, "table"}};

} // namespace

template <> std::span<const NamedValue<TerrainShape>> names_of<TerrainShape>() { return terrain_shape_names; }
template <> std::span<const NamedValue<KernelType>> names_of<KernelType>() { return kernel_names; }
template <> std::span<const NamedValue<DensityMethod>> names_of<DensityMethod>() { return density_method_names; }
template <> std::span<const NamedValue<EosType>> names_of<EosType>() { return eos_names; }
template <> std::span<const NamedValue<IntegratorType>> names_of<IntegratorType>() { return integrator_names; }
template <> std::span<const NamedValue<Width>> names_of<Width>() { return width_names; }
template <> std::span<const NamedValue<InitialVelocity>> names_of<InitialVelocity>() { return initial_velocity_names; }

bool parse_kernel(const std::string& text, KernelType& type) { return parse_name(text, type); }
std::string kernel_name(KernelType type) { return name_of(type); }
bool parse_density_method(const std::string& text, DensityMethod& method) { return parse_name(text, method); }
std::string density_method_name(DensityMethod method) { return name_of(method); }
bool parse_eos(const std::string& text, EosType& type) { return parse_name(text, type); }
std::string eos_name(EosType type) { return name_of(type); }
bool parse_integrator(const std::string& text, IntegratorType& type) { return parse_name(text, type); }
std::string integrator_name(IntegratorType type) { return name_of(type); }
bool parse_width(const std::string& text, Width& width) { return parse_name(text, width); }
std::string width_name(Width width) { return name_of(width); }

bool is_picture_field(const std::string& field) {
  return field == "speed" || field == "rho" || field == "P" || field == "kind" || field == "w" || field == "u_minus_U";
}
std::string picture_fields() { return "speed, rho, P, kind, w, u_minus_U"; }

} // namespace revsph
