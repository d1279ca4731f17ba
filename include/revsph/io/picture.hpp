// A PNG picture of a snapshot: particles as dots in the x-z plane coloured
// by a field on a fixed colour map, with axes (ticks labelled in m or km),
// a labelled colour bar, and a title naming the field, its units and the
// vertical exaggeration. Native, so every run leaves a picture without
// Python.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/names.hpp" // is_picture_field

#include <functional>
#include <string>

namespace revsph {

// What the picture shows: the region (m, box coordinates; the first and
// last axes), how much the vertical is stretched against the horizontal
// (1: true aspect ratio), and U (or U(z)) for the field u_minus_U.
struct PictureFrame {
  Vector3 lower{0, 0, 0};
  Vector3 upper{1, 1, 1};
  double exaggeration = 1.0;
  BackgroundFlow flow;
};

// The frame of a scene: the whole box at true aspect ratio, or for a scene
// with terrain a window of six ridge half-widths either side of the crest
// (at most the channel), stretched vertically so it can be read.
PictureFrame picture_frame(const Scene& scene);

// Throws std::invalid_argument for an unknown field, std::runtime_error on
// an I/O error. Returns the colour range used.
std::pair<double, double> write_picture(const std::string& path, const StateRecord& state, const std::string& field,
                                        const PictureFrame& frame);
// The particles a piece of rows at a time: rows(visit) calls visit on each
// piece (a record with x, v, density, pressure and kind), and is called
// once for each pass over the particles the picture makes.
using PictureRows = std::function<void(const std::function<void(const StateRecord&)>& visit)>;
std::pair<double, double> write_picture(const std::string& path, const PictureRows& rows, int dimension,
                                        const std::string& field, const PictureFrame& frame);

// speed, rho, P, kind, w (the vertical velocity) or u_minus_U (the
// horizontal velocity less the background flow).

} // namespace revsph
