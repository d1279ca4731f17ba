// The calibration of the wall layers under terrain, for walls conveyed with
// the flow. At t = 0 every wall particle under the ground has the mass and
// entropy constant K that fit where it stands (rho(z) of its elevated
// height, K for the background pressure at its own SPH density). Conveyed
// along h(x), a particle from flat ground carried over a 100 m ridge kept
// its flat-ground values: its pressure stood B(z) h/H (up to 17 Pa per metre
// of lift) off the background, so the ground pushed over the ridge and
// pulled behind it, and the gas over the walls that had stood on the ridge
// at t = 0 broke into particle-scale noise (docs/mountain-waves.md).
// Here a conveyed particle takes, wherever it is, the values the t = 0 wall
// had at that place: those of the two t = 0 particles of its layer either
// side of it, linearly weighted. A function of the shift only, so a reversed
// run retraces it, and at whole-spacing shifts the wall is the t = 0 wall.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <vector>

namespace revsph {

class WallConveyor {
public:
  // One t = 0 wall particle under the ground: its id, x (m), depth below
  // h(x) (m), mass and constant.
  struct Site {
    std::size_t id;
    double x, depth, mass, constant;
  };

  WallConveyor() = default;
  // `spacing` is the scene's spacing and `period` the channel length; the
  // columns are those of the setup, period/n apart with n = round(period /
  // spacing). Every layer must hold one particle per column.
  WallConveyor(const std::vector<Site>& sites, std::size_t id_count, double spacing, double period)
      : row_of_(id_count, 0), column_of_(id_count, 0) {
    columns_ = static_cast<std::size_t>(std::max(1LL, std::llround(period / spacing)));
    spacing_ = period / static_cast<double>(columns_);
    std::map<long long, std::size_t> rows; // depth in 1/1000 spacing -> row
    for (const Site& site : sites) rows.emplace(std::llround(site.depth / spacing * 1000.0), rows.size());
    mass_.assign(rows.size() * columns_, std::nan(""));
    constant_.assign(rows.size() * columns_, std::nan(""));
    for (const Site& site : sites) {
      const std::size_t row = rows.at(std::llround(site.depth / spacing * 1000.0));
      const long long column = std::llround(site.x / spacing_ - 0.5);
      if (column < 0 || static_cast<std::size_t>(column) >= columns_ || !std::isnan(mass_[row * columns_ + column])) {
        throw std::logic_error("wall conveyor: the wall under the terrain is not one particle per column and layer");
      }
      row_of_[site.id] = static_cast<std::uint32_t>(row);
      column_of_[site.id] = static_cast<std::uint32_t>(column);
      mass_[row * columns_ + column] = site.mass;
      constant_[row * columns_ + column] = site.constant;
    }
    for (double m : mass_) {
      if (std::isnan(m)) throw std::logic_error("wall conveyor: a wall layer under the terrain has a gap");
    }
  }

  bool empty() const { return mass_.empty(); }

  // A shift of `shift` metres along x (either sign) in whole columns and
  // the fraction of one beyond: the same for every particle, so a caller
  // placing the whole wall computes it once.
  struct Shift {
    long long columns;
    double fraction;
  };
  Shift shift_of(double shift) const {
    const double moved = shift / spacing_;
    const double whole = std::floor(moved);
    const long long count = static_cast<long long>(columns_);
    long long columns = static_cast<long long>(whole) % count;
    if (columns < 0) columns += count;
    return {columns, moved - whole};
  }

  // The t = 0 values at the place particle `id` has reached after `shift`.
  struct Values {
    double mass, constant;
  };
  Values at(std::size_t id, const Shift& shift) const {
    const std::size_t column = (column_of_[id] + static_cast<std::size_t>(shift.columns)) % columns_;
    const std::size_t here = row_of_[id] * columns_ + column;
    const std::size_t next = row_of_[id] * columns_ + (column + 1) % columns_;
    const double f = shift.fraction;
    return {(1.0 - f) * mass_[here] + f * mass_[next], (1.0 - f) * constant_[here] + f * constant_[next]};
  }
  Values at(std::size_t id, double shift) const { return at(id, shift_of(shift)); }

private:
  double spacing_ = 0;
  std::size_t columns_ = 0;
  std::vector<std::uint32_t> row_of_, column_of_; // by id
  std::vector<double> mass_, constant_;           // row x column, t = 0 values
};

} // namespace revsph
