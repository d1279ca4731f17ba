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
#include <string>
#include <utility>
#include <vector>

namespace revsph {

// The calibration as data, what a snapshot stores: the t = 0 mass and K of
// the wall under the terrain by layer (row) and column, columns `spacing`
// metres apart, and each particle's row and column by id. In a run the
// conveyor (WallConveyor) keeps the rows and columns of the conveyed walls
// only, so its memory grows with the walls, not with the particles.
struct ConveyorTable {
  double spacing = 0;      // m, between columns
  std::size_t columns = 0;
  std::vector<std::uint32_t> row_of, column_of; // by id
  std::vector<double> mass, constant;           // row x column

  bool empty() const { return mass.empty(); }
  std::size_t rows() const { return columns ? mass.size() / columns : 0; }
  friend bool operator==(const ConveyorTable&, const ConveyorTable&) = default;

  // Why the table cannot serve `id_count` particles ("" when it can): the
  // shapes, and every row and column in range.
  std::string defect(std::size_t id_count) const {
    if (columns == 0 || !(spacing > 0) || mass.size() % columns != 0 || constant.size() != mass.size()) {
      return "its table is not rows x columns";
    }
    if (row_of.size() != id_count || column_of.size() != id_count) return "it is not for this many particles";
    for (std::size_t id = 0; id < id_count; ++id) {
      if (row_of[id] >= rows() || column_of[id] >= columns) return "a particle's row or column lies outside its table";
    }
    return "";
  }
};

// Entries sorted by ascending `id`, one a conveyed wall: whether their ids
// are one run (the setup generates the walls under the terrain one after
// another), and the entry of `id` (null when none): by offset in a run,
// else by binary search.
template <class Entry>
bool ids_in_one_run(const std::vector<Entry>& entries) {
  return entries.empty() || entries.back().id - entries.front().id + 1 == entries.size();
}
template <class Entry>
const Entry* entry_of(const std::vector<Entry>& entries, bool one_run, std::size_t id) {
  if (entries.empty()) return nullptr;
  if (one_run) {
    const std::size_t offset = id - entries.front().id; // wraps above the run for a lower id
    return offset < entries.size() ? &entries[offset] : nullptr;
  }
  const auto found = std::lower_bound(entries.begin(), entries.end(), id,
                                      [](const Entry& entry, std::size_t key) { return entry.id < key; });
  return found != entries.end() && found->id == id ? &*found : nullptr;
}

class WallConveyor {
public:
  // One t = 0 wall particle under the ground: its id, x (m), depth below
  // h(x) (m), mass and constant.
  struct Site {
    std::size_t id;
    double x, depth, mass, constant;
  };

  WallConveyor() = default;
  // A table already made (read from a snapshot; ConveyorTable::defect empty
  // for `id_count` particles), for the conveyed walls `ids` (ascending).
  WallConveyor(const ConveyorTable& table, const std::vector<std::uint32_t>& ids)
      : spacing_(table.spacing), columns_(table.columns), id_count_(table.row_of.size()), mass_(table.mass),
        constant_(table.constant) {
    places_.reserve(ids.size());
    for (const std::uint32_t id : ids) places_.push_back({id, table.row_of[id], table.column_of[id]});
    contiguous_ = ids_in_one_run(places_);
  }
  // `spacing` is the scene's spacing and `period` the channel length; the
  // columns are those of the setup, period/n apart with n = round(period /
  // spacing). Every layer must hold one particle per column. Rows are
  // numbered in the order their depths first appear among `sites`.
  WallConveyor(const std::vector<Site>& sites, std::size_t id_count, double spacing, double period) : id_count_(id_count) {
    columns_ = static_cast<std::size_t>(std::max(1LL, std::llround(period / spacing)));
    spacing_ = period / static_cast<double>(columns_);
    std::map<long long, std::size_t> rows; // depth in 1/1000 spacing -> row
    for (const Site& site : sites) rows.emplace(std::llround(site.depth / spacing * 1000.0), rows.size());
    mass_.assign(rows.size() * columns_, std::nan(""));
    constant_.assign(rows.size() * columns_, std::nan(""));
    places_.reserve(sites.size());
    for (const Site& site : sites) {
      const std::size_t row = rows.at(std::llround(site.depth / spacing * 1000.0));
      const long long column = std::llround(site.x / spacing_ - 0.5);
      if (column < 0 || static_cast<std::size_t>(column) >= columns_ || !std::isnan(mass_[row * columns_ + column])) {
        throw std::logic_error("wall conveyor: the wall under the terrain is not one particle per column and layer");
      }
      places_.push_back({static_cast<std::uint32_t>(site.id), static_cast<std::uint32_t>(row), static_cast<std::uint32_t>(column)});
      mass_[row * columns_ + column] = site.mass;
      constant_[row * columns_ + column] = site.constant;
    }
    for (double m : mass_) {
      if (std::isnan(m)) throw std::logic_error("wall conveyor: a wall layer under the terrain has a gap");
    }
    std::sort(places_.begin(), places_.end(), [](const Place& a, const Place& b) { return a.id < b.id; });
    contiguous_ = ids_in_one_run(places_);
  }

  bool empty() const { return mass_.empty(); }
  // The calibration as data, every particle's row and column by id (0 for
  // the particles that are not conveyed walls), as snapshots hold it.
  ConveyorTable table() const {
    ConveyorTable t;
    if (empty()) return t;
    t.spacing = spacing_;
    t.columns = columns_;
    t.row_of.assign(id_count_, 0);
    t.column_of.assign(id_count_, 0);
    for (const Place& place : places_) {
      t.row_of[place.id] = place.row;
      t.column_of[place.id] = place.column;
    }
    t.mass = mass_;
    t.constant = constant_;
    return t;
  }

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

  // The t = 0 values at the place the conveyed wall `id` has reached after `shift`.
  struct Values {
    double mass, constant;
  };
  Values at(std::size_t id, const Shift& shift) const {
    const Place* found = entry_of(places_, contiguous_, id);
    if (!found) throw std::logic_error("wall conveyor: not a conveyed wall");
    const std::size_t column = (found->column + static_cast<std::size_t>(shift.columns)) % columns_;
    const std::size_t here = found->row * columns_ + column;
    const std::size_t next = found->row * columns_ + (column + 1) % columns_;
    const double f = shift.fraction;
    return {(1.0 - f) * mass_[here] + f * mass_[next], (1.0 - f) * constant_[here] + f * constant_[next]};
  }
  Values at(std::size_t id, double shift) const { return at(id, shift_of(shift)); }

private:
  // A conveyed wall's row and column of the t = 0 table.
  struct Place {
    std::uint32_t id, row, column;
  };
  double spacing_ = 0;      // m, between columns
  std::size_t columns_ = 0;
  std::size_t id_count_ = 0; // the scene's particles (the table's rows by id)
  std::vector<Place> places_; // ascending id: the conveyed walls only
  bool contiguous_ = true;    // the ids are places_.front().id, ..., + size - 1
  std::vector<double> mass_, constant_; // row x column
};

} // namespace revsph
