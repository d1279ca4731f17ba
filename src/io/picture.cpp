#include "revsph/io/picture.hpp"
#include "revsph/io/snapshot.hpp"
#include "revsph/names.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>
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

// A 5 x 7 pixel font for the labels: '#' marks a pixel.
struct Glyph {
  char c;
  const char* rows[7];
};
constexpr Glyph font[] = {
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"####.", "....#", "....#", ".###.", "....#", "....#", "####."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'^', {"..#..", ".#.#.", "#...#", ".....", ".....", ".....", "....."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
    {'b', {"#....", "#....", "####.", "#...#", "#...#", "#...#", "####."}},
    {'c', {".....", ".....", ".###.", "#....", "#....", "#...#", ".###."}},
    {'d', {"....#", "....#", ".####", "#...#", "#...#", "#...#", ".####"}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {'f', {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."}},
    {'g', {".....", ".####", "#...#", "#...#", ".####", "....#", ".###."}},
    {'h', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
    {'j', {"...#.", ".....", "..##.", "...#.", "...#.", "#..#.", ".##.."}},
    {'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."}},
    {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'m', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#...#", "#...#"}},
    {'n', {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
    {'p', {".....", ".....", "####.", "#...#", "####.", "#....", "#...."}},
    {'q', {".....", ".....", ".####", "#...#", ".####", "....#", "....#"}},
    {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
    {'s', {".....", ".....", ".####", "#....", ".###.", "....#", "####."}},
    {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
    {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
    {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
    {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
    {'y', {".....", ".....", "#...#", "#...#", ".####", "....#", ".###."}},
    {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
};

constexpr int glyph_advance = 6; // 5 pixels and a gap

struct Canvas {
  int width, height;
  std::vector<Rgb> pixels;

  Canvas(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, Rgb{255, 255, 255}) {}
  void set(int x, int y, Rgb c) {
    if (x >= 0 && x < width && y >= 0 && y < height) pixels[static_cast<std::size_t>(y) * width + x] = c;
  }
  // Text with its top-left corner at (x, y); characters the font lacks are blanks.
  void text(int x, int y, const std::string& line, Rgb c = Rgb{0, 0, 0}) {
    for (char ch : line) {
      for (const Glyph& glyph : font) {
        if (glyph.c != ch) continue;
        for (int row = 0; row < 7; ++row) {
          for (int column = 0; column < 5; ++column) {
            if (glyph.rows[row][column] == '#') set(x + column, y + row, c);
          }
        }
      }
      x += glyph_advance;
    }
  }
  static int text_width(const std::string& line) { return static_cast<int>(line.size()) * glyph_advance - 1; }
};

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// Tick positions: a step of 1, 2 or 5 x 10^k giving five to ten ticks.
std::vector<double> ticks(double low, double high) {
  const double raw = (high - low) / 7.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    if (factor * power >= raw) {
      step = factor * power;
      break;
    }
  }
  std::vector<double> out;
  for (double t = std::ceil(low / step) * step; t <= high + 1e-9 * step; t += step) out.push_back(std::fabs(t) < 1e-9 * step ? 0.0 : t);
  return out;
}

bool signed_field(const std::string& field) { return field == "w" || field == "u_minus_U"; }

std::string field_label(const std::string& field) {
  if (field == "speed") return "speed (m/s)";
  if (field == "rho") return "rho (kg/m^3)";
  if (field == "P") return "P (Pa)";
  if (field == "w") return "w (m/s)";
  if (field == "u_minus_U") return "u - U (m/s)";
  return "kind (0 fluid, 1 wall)";
}

double field_value(const StateRecord& state, const std::string& field, std::size_t i, const BackgroundFlow& flow) {
  if (field == "speed") {
    double s2 = 0;
    for (int axis = 0; axis < state.dimension; ++axis) s2 += state.v[axis][i] * state.v[axis][i];
    return std::sqrt(s2);
  }
  if (field == "rho") return state.density[i];
  if (field == "P") return state.pressure[i];
  if (field == "w") return state.v[1][i];
  if (field == "u_minus_U") return state.v[0][i] - flow.at(state.x[state.dimension - 1][i]);
  return state.kind[i];
}

// Blue -> white -> red, for fields of either sign around 0.
Rgb diverging(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double f = t < 0.5 ? t / 0.5 : (1.0 - t) / 0.5; // 0 at the ends, 1 in the middle
  const auto channel = [&](double end) { return static_cast<unsigned char>(255.0 * (end + (1.0 - end) * f)); };
  return t < 0.5 ? Rgb{channel(0.13), channel(0.40), channel(0.67)} : Rgb{channel(0.70), channel(0.09), channel(0.17)};
}

// The colour range over the fluid particles in the frame (signed fields:
// symmetric about 0).
std::pair<double, double> colour_range(const PictureRows& rows, const std::string& field, const PictureFrame& frame) {
  double low = INFINITY, high = -INFINITY;
  rows([&](const StateRecord& state) {
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (state.kind[i] != 0 && field != "kind") continue;
      if (state.x[0][i] < frame.lower[0] || state.x[0][i] > frame.upper[0]) continue;
      const double value = field_value(state, field, i, frame.flow);
      low = std::min(low, value);
      high = std::max(high, value);
    }
  });
  if (signed_field(field)) {
    const double largest = std::max(std::fabs(low), std::fabs(high));
    low = -largest;
    high = largest;
  }
  if (!(high > low)) high = low + 1.0;
  return {low, high};
}

// One axis: the line, ticks every nice step, their values in km or m.
struct AxisScale {
  double unit;      // m per displayed unit
  const char* name; // "km" or "m"
};
AxisScale axis_scale(double span) { return span >= 10000.0 ? AxisScale{1000.0, "km"} : AxisScale{1.0, "m"}; }

} // namespace

PictureFrame picture_frame(const Scene& scene) {
  PictureFrame frame;
  frame.lower = scene.box_lower();
  frame.upper = scene.box_upper();
  frame.flow = scene.background_flow();
  if (scene.terrain.enabled) {
    const double half = std::min(0.5 * scene.size[0], 6.0 * scene.terrain.half_width);
    frame.lower[0] = scene.terrain.crest - half;
    frame.upper[0] = scene.terrain.crest + half;
    // Stretched to about 400 of the 800 pixels, in whole factors.
    const double true_height = 800.0 * (frame.upper[1] - frame.lower[1]) / (2.0 * half);
    frame.exaggeration = std::max(1.0, std::round(400.0 / true_height));
  }
  return frame;
}

namespace {

// The plot area on the canvas and the frame it shows.
struct Plot {
  const PictureFrame& frame;
  int left, top, width, height;
  double span_x() const { return frame.upper[0] - frame.lower[0]; }
  double span_y() const { return frame.upper[1] - frame.lower[1]; }
  int column(double x) const { return left + static_cast<int>((x - frame.lower[0]) / span_x() * width); }
  int row(double y) const { return top + height - 1 - static_cast<int>((y - frame.lower[1]) / span_y() * height); }
  bool inside(int x, int y) const { return x >= left && x < left + width && y >= top && y < top + height; }
  bool shows(double x) const { return x >= frame.lower[0] && x <= frame.upper[0]; }
};

// The particles of one piece of rows, each a dot of the given radii.
template <class Colour>
void draw_piece(Canvas& canvas, const Plot& plot, const StateRecord& state, const std::string& field, Colour&& colour_of,
                int radius_x, int radius_y) {
  for (std::size_t i = 0; i < state.size(); ++i) {
    if (!plot.shows(state.x[0][i])) continue;
    const bool wall = state.kind[i] != 0;
    const Rgb c = wall && field != "kind" ? Rgb{150, 150, 150} : colour_of(field_value(state, field, i, plot.frame.flow));
    const int px = plot.column(state.x[0][i]), py = plot.row(state.x[1][i]);
    for (int dy = -radius_y; dy <= radius_y; ++dy) {
      for (int dx = -radius_x; dx <= radius_x; ++dx) {
        if (plot.inside(px + dx, py + dy)) canvas.set(px + dx, py + dy, c);
      }
    }
  }
}

// Every particle in the frame as a dot about the particle spacing across
// (the frame's area per particle in it); walls grey unless drawn by kind.
template <class Colour>
void draw_particles(Canvas& canvas, const Plot& plot, const PictureRows& rows, const std::string& field, Colour&& colour_of) {
  double count = 0;
  rows([&](const StateRecord& state) {
    for (std::size_t i = 0; i < state.size(); ++i) count += plot.shows(state.x[0][i]);
  });
  const double spacing = std::sqrt(plot.span_x() * plot.span_y() / std::max(1.0, count));
  const int radius_x = std::max(0, static_cast<int>(std::ceil(0.5 * spacing / plot.span_x() * plot.width - 0.5)));
  const int radius_y = std::max(0, static_cast<int>(std::ceil(0.5 * spacing / plot.span_y() * plot.height - 0.5)));
  rows([&](const StateRecord& state) { draw_piece(canvas, plot, state, field, colour_of, radius_x, radius_y); });
}

// The border, ticks with their values (m, or km for extents of 10 km and
// more) and the axis names.
void draw_axes(Canvas& canvas, const Plot& plot, int dimension) {
  const Rgb ink{0, 0, 0};
  const int left = plot.left, top = plot.top, width = plot.width, height = plot.height;
  for (int x = left - 1; x <= left + width; ++x) {
    canvas.set(x, top - 1, ink);
    canvas.set(x, top + height, ink);
  }
  for (int y = top - 1; y <= top + height; ++y) {
    canvas.set(left - 1, y, ink);
    canvas.set(left + width, y, ink);
  }
  const AxisScale horizontal = axis_scale(plot.span_x()), vertical = axis_scale(plot.span_y());
  for (double t : ticks(plot.frame.lower[0] / horizontal.unit, plot.frame.upper[0] / horizontal.unit)) {
    const int x = plot.column(t * horizontal.unit);
    for (int k = 0; k < 5; ++k) canvas.set(x, top + height + 1 + k, ink);
    const std::string label = number_text(t);
    canvas.text(x - Canvas::text_width(label) / 2, top + height + 8, label);
  }
  for (double t : ticks(plot.frame.lower[1] / vertical.unit, plot.frame.upper[1] / vertical.unit)) {
    const int y = plot.row(t * vertical.unit);
    for (int k = 0; k < 5; ++k) canvas.set(left - 2 - k, y, ink);
    const std::string label = number_text(t);
    canvas.text(left - 9 - Canvas::text_width(label), y - 3, label);
  }
  const std::string x_title = std::string("x (") + horizontal.name + ")";
  canvas.text(left + width / 2 - Canvas::text_width(x_title) / 2, top + height + 24, x_title);
  canvas.text(4, 8, std::string(dimension == 2 ? "z (" : "y (") + vertical.name + ")");
}

// The colour bar right of the plot: low at the bottom, high at the top,
// labelled at both ends and the middle.
template <class Colour>
void draw_colour_bar(Canvas& canvas, const Plot& plot, double low, double high, bool symmetric, Colour&& colour_of) {
  const int bar_left = plot.left + plot.width + 20, bar_width = 18;
  for (int y = plot.top; y < plot.top + plot.height; ++y) {
    const double t = 1.0 - static_cast<double>(y - plot.top) / std::max(1, plot.height - 1);
    for (int x = bar_left; x < bar_left + bar_width; ++x) canvas.set(x, y, colour_of(low + t * (high - low)));
  }
  for (double t : {0.0, 0.5, 1.0}) {
    const int y = plot.top + static_cast<int>((1.0 - t) * (plot.height - 1));
    for (int k = 1; k <= 4; ++k) canvas.set(bar_left - k, y, Rgb{0, 0, 0});
    const double value = t == 0.5 && symmetric ? 0.0 : low + t * (high - low);
    canvas.text(bar_left + bar_width + 5, std::clamp(y - 3, plot.top, plot.top + plot.height - 7), number_text(value));
  }
}

} // namespace

std::pair<double, double> write_picture(const std::string& path, const StateRecord& state, const std::string& field,
                                        const PictureFrame& frame) {
  return write_picture(path, [&](const std::function<void(const StateRecord&)>& visit) { visit(state); }, state.dimension,
                       field, frame);
}

std::pair<double, double> write_picture(const std::string& path, const PictureRows& rows, int dimension,
                                        const std::string& field, const PictureFrame& frame) {
  if (!is_picture_field(field)) throw std::invalid_argument("unknown picture field '" + field + "' (" + picture_fields() + ")");
  const double span_x = frame.upper[0] - frame.lower[0];
  const double span_y = frame.upper[1] - frame.lower[1];
  const int plot_width = 800;
  const int plot_height = std::clamp(static_cast<int>(plot_width * frame.exaggeration * span_y / span_x), 100, 1600);
  const Plot plot{frame, 70, 24, plot_width, plot_height};
  Canvas canvas(plot.left + plot_width + 130, plot.top + plot_height + 40);
  const auto [low, high] = colour_range(rows, field, frame);
  const auto colour_of = [&, low = low, high = high](double value) {
    const double t = (value - low) / (high - low);
    return signed_field(field) ? diverging(t) : colour(t);
  };
  draw_particles(canvas, plot, rows, field, colour_of);
  draw_axes(canvas, plot, dimension);
  draw_colour_bar(canvas, plot, low, high, signed_field(field), colour_of);
  // Title: the field and what the picture really shows once its height is clamped.
  const double exaggeration = (plot_height / span_y) / (plot_width / span_x);
  char stretch[64];
  if (std::fabs(exaggeration - 1.0) < 0.01) std::snprintf(stretch, sizeof stretch, "true aspect ratio");
  else std::snprintf(stretch, sizeof stretch, "vertical exaggeration %.2gx", exaggeration);
  canvas.text(plot.left, 8, field_label(field) + ", " + stretch);
  write_file_atomically(path, encode_png(canvas.width, canvas.height, canvas.pixels));
  return {low, high};
}

} // namespace revsph
