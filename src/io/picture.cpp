#include "revsph/io/picture.hpp"
#include "revsph/io/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <zlib.h>

namespace revsph {

namespace {

struct Rgb {
  unsigned char r, g, b;
};

// A perceptually ordered map (dark blue -> teal -> yellow), piecewise linear.
Rgb colour(double t) {
  static const double stops[5][3] = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](int c) { return static_cast<unsigned char>(255.0 * (stops[i][c] * (1 - f) + stops[i + 1][c] * f)); };
  return {mix(0), mix(1), mix(2)};
}

void put_u32(std::string& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((value >> shift) & 0xff));
}

void chunk(std::string& out, const char* type, const std::string& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  std::string body = std::string(type, 4) + data;
  out += body;
  put_u32(out, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

std::string encode_png(int width, int height, const std::vector<Rgb>& pixels) {
  std::string raw;
  raw.reserve(static_cast<std::size_t>(height) * (1 + 3 * width));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0); // filter: none
    for (int x = 0; x < width; ++x) {
      const Rgb& p = pixels[static_cast<std::size_t>(y) * width + x];
      raw.push_back(static_cast<char>(p.r));
      raw.push_back(static_cast<char>(p.g));
      raw.push_back(static_cast<char>(p.b));
    }
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string compressed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(compressed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), 6) != Z_OK) {
    throw std::runtime_error("PNG compression failed");
  }
  compressed.resize(size);
  std::string out = "\x89PNG\r\n\x1a\n";
  std::string header;
  put_u32(header, static_cast<std::uint32_t>(width));
  put_u32(header, static_cast<std::uint32_t>(height));
  header += std::string("\x08\x02\x00\x00\x00", 5); // 8 bit RGB
  chunk(out, "IHDR", header);
  chunk(out, "IDAT", compressed);
  chunk(out, "IEND", "");
  return out;
}

double field_value(const StateRecord& state, const std::string& field, std::size_t i) {
  if (field == "speed") {
    double s2 = 0;
    for (int axis = 0; axis < state.dimension; ++axis) s2 += state.v[axis][i] * state.v[axis][i];
    return std::sqrt(s2);
  }
  if (field == "rho") return state.density[i];
  if (field == "P") return state.pressure[i];
  return state.kind[i];
}

} // namespace

bool is_picture_field(const std::string& field) {
  return field == "speed" || field == "rho" || field == "P" || field == "kind";
}

std::pair<double, double> write_picture(const std::string& path, const StateRecord& state, const std::string& field,
                                        const Vector3& box_lower, const Vector3& box_upper) {
  if (!is_picture_field(field)) throw std::invalid_argument("unknown picture field '" + field + "' (speed, rho, P, kind)");
  const double span_x = box_upper[0] - box_lower[0];
  const double span_y = box_upper[1] - box_lower[1];
  const int plot_width = 800;
  const int plot_height = std::clamp(static_cast<int>(plot_width * span_y / span_x), 100, 1600);
  const int bar = 60; // colour bar strip on the right
  const int width = plot_width + bar, height = plot_height;
  std::vector<Rgb> pixels(static_cast<std::size_t>(width) * height, Rgb{255, 255, 255});

  double low = INFINITY, high = -INFINITY;
  for (std::size_t i = 0; i < state.size(); ++i) {
    if (state.kind[i] != 0 && field != "kind") continue;
    const double value = field_value(state, field, i);
    low = std::min(low, value);
    high = std::max(high, value);
  }
  if (!(high > low)) high = low + 1.0;
  // Dot radius: about half the mean particle spacing on screen.
  const double area = span_x * span_y / std::max<std::size_t>(1, state.size());
  const int radius = std::max(1, static_cast<int>(0.5 * std::sqrt(area) / span_x * plot_width));
  for (std::size_t i = 0; i < state.size(); ++i) {
    const bool wall = state.kind[i] != 0;
    const Rgb c = wall && field != "kind" ? Rgb{150, 150, 150} : colour((field_value(state, field, i) - low) / (high - low));
    const int px = static_cast<int>((state.x[0][i] - box_lower[0]) / span_x * plot_width);
    const int py = plot_height - 1 - static_cast<int>((state.x[1][i] - box_lower[1]) / span_y * plot_height);
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        const int x = px + dx, y = py + dy;
        if (x >= 0 && x < plot_width && y >= 0 && y < plot_height) pixels[static_cast<std::size_t>(y) * width + x] = c;
      }
    }
  }
  // Colour bar: low at the bottom, high at the top.
  for (int y = 10; y < height - 10; ++y) {
    const Rgb c = colour(1.0 - static_cast<double>(y - 10) / std::max(1, height - 21));
    for (int x = plot_width + 20; x < plot_width + 40; ++x) pixels[static_cast<std::size_t>(y) * width + x] = c;
  }
  write_file_atomically(path, encode_png(width, height, pixels));
  return {low, high};
}

} // namespace revsph
