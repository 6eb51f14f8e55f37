// Progress of the frame loop and the output folder of the `biofab` command.
#include "command/command_internal.h"

#include "fabcore/error.h"
#include "output/text_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <ostream>

namespace biofab::detail {

namespace {

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--:--";
  const long total = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (total >= 3600) std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  else std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
  return buffer;
}

}  // namespace

Progress::Progress(std::ostream& stream, bool quiet, bool terminal, int frames)
    : stream_(stream), quiet_(quiet), terminal_(terminal), frames_(frames), start_(fabcore::Clock::now()) {}

void Progress::update(int frame, double time) {
  if (quiet_) return;
  const double elapsed = fabcore::seconds_since(start_);
  const double eta = frame > 0 ? elapsed / frame * (frames_ - frame) : std::numeric_limits<double>::quiet_NaN();
  if (terminal_) {
    if (frame < frames_ && elapsed - last_draw_ < 0.1) return;
    last_draw_ = elapsed;
    constexpr int bar = 30;
    const int filled = frames_ > 0 ? bar * frame / frames_ : bar;
    stream_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(bar - filled), ' ') << "] frame " << frame << "/" << frames_
            << "  t " << format("%.4g", time) << "  ETA " << clock_text(eta) << "   " << std::flush;
    if (frame == frames_) stream_ << "\n" << std::flush;
  } else {
    const int tenth = std::max(1, frames_ / 10);
    if (frame != frames_ && frame % tenth != 0) return;
    stream_ << "frame " << frame << "/" << frames_ << "  t " << format("%.4g", time) << "  elapsed "
            << format("%.1f", elapsed) << " s";
    if (frame > 0) stream_ << "  ETA " << format("%.1f", eta) << " s";
    stream_ << "\n" << std::flush;
  }
}

void Progress::abandon() {
  if (!quiet_ && terminal_) stream_ << "\n" << std::flush;
}

std::string join_path(const std::string& folder, const std::string& name) {
  return (std::filesystem::path(folder) / name).string();
}

void require_folder_or_nothing(const std::string& path) {
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_directory(path, error))
    throw fabcore::InputError("--out " + path + ": exists and is not a folder; choose another output folder");
}

void make_folder(const std::string& path) {
  require_folder_or_nothing(path);
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw fabcore::InputError("--out " + path + ": cannot create the folder (" + error.message() + ")");
}

}  // namespace biofab::detail
