#include "progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace revsph::cli {

Progress::Progress(std::string label, long long total, const Engine& engine)
    : label_(std::move(label)), total_(total), engine_(engine), terminal_(isatty(STDERR_FILENO) != 0),
      next_report_(total / 10), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

void Progress::update(long long done) {
  const auto now = std::chrono::steady_clock::now();
  if (terminal_) {
    if (now - last_draw_ < std::chrono::milliseconds(200) && done < total_) return;
  } else {
    // Quiet for runs that finish within a couple of seconds.
    if (total_ < 100 || done < next_report_ || done >= total_ || now - start_ < std::chrono::seconds(2)) return;
    while (next_report_ <= done) next_report_ += std::max(1LL, total_ / 10);
  }
  last_draw_ = now;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  const double particles = static_cast<double>(engine_.info().fluid_particles + engine_.info().wall_particles);
  const double rate = seconds > 0 ? particles * static_cast<double>(done) / seconds : 0.0;
  const double eta = done > 0 ? seconds / static_cast<double>(done) * static_cast<double>(total_ - done) : 0.0;
  std::fprintf(stderr, "%s  %s: step %lld/%lld, t = %.6g s, %.3g particle-steps/s, ETA %.0f s%s", terminal_ ? "\r" : "",
               label_.c_str(), done, total_, engine_.time(), rate, eta, terminal_ ? "   " : "\n");
  drawn_ = true;
}

void Progress::finish() {
  if (terminal_ && drawn_) std::fprintf(stderr, "\n");
}

} // namespace revsph::cli
