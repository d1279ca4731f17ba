// A PNG picture of a snapshot: particles as dots in the x-y plane coloured
// by a field (speed, rho, P or kind) on a fixed colour map, with a colour
// bar. Native, so every run leaves a picture without Python.
#pragma once

#include "revsph/engine.hpp"

#include <string>

namespace revsph {

// Throws std::invalid_argument for an unknown field, std::runtime_error on
// an I/O error. Returns the colour range used.
std::pair<double, double> write_picture(const std::string& path, const StateRecord& state, const std::string& field,
                                        const Vector3& box_lower, const Vector3& box_upper);

bool is_picture_field(const std::string& field);

} // namespace revsph
