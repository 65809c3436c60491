#pragma once
// posicast identify: the natural frequency and damping (with their uncertainties) of a logged
// free decay (identify/mode_fit.hpp), in a window given by --from/--to or found after the last
// change of a command column (identify/window.hpp). posicast identify-drive: the dead-zone
// widths and rate limit of a drive from its commanded and measured velocity
// (identify/drive_fit.hpp). Errors about the data name the file.
#include <cstddef>
#include <optional>
#include <string>

#include "commands/report.hpp"

namespace posicast::cli {

// A time of a log's window: seconds as in its time column, or (from_start, typed "+12.5") seconds
// after its first row.
struct LogTime {
  double s = 0.0;
  bool from_start = false;
};

// A log whose first time is above epoch_threshold s is taken for epoch timestamps (Unix seconds):
// identify then reports its window's ends from the log's start, and the start as a UTC date.
inline constexpr double epoch_threshold = 1e8;

struct IdentifyRequest {
  std::string in;                                // CSV log
  CsvColumns columns{};                          // time and signal (default: the first two columns)
  std::optional<std::string> command_column;     // with it, the window starts after the last change
  std::optional<LogTime> from, to;               // override the window's ends
  double settle = 1.0;                           // s after the command's last change
  std::size_t modes = 1;                         // 1 to max_modes
  double scale = 1.0;                            // --scale K > 0: the signal fitted is K times the column's
  std::optional<std::string> unit = {};          // --unit: the scaled signal's unit (e.g. rad), stated
  std::size_t max_rows = limits::log_rows;       // --max-rows: the log is read whole
  std::optional<std::string> input_column = {};  // with it, a forced fit (identify/forced_fit.hpp)
  InputKind input = InputKind::velocity;         // what the input column holds
};
// Throws Error if from >= to, or (naming the file) if the log or the fit is refused. JSON "from" and
// "to" are the window's ends as in the time column; with epoch timestamps also "start_epoch" (the
// first row's time) and "from_start"/"to_start" (the ends after it), the text giving those and the
// start as an ISO 8601 UTC date. JSON "scale" and "unit" (null if none), when either is given, state the signal's;
// amplitude, offset, drift and residual are in it. Throws Error if the scale makes a value non-finite.
Report identify_report(const IdentifyRequest& request);

// The fields of identify --json a fit gives (Python's identify() returns the same): modes, offset,
// drift, residual_rms, from, to, samples, method, noise {model, ar, sigma, whiteness_p, lags},
// warnings, and with one mode its fields at the top level.
nlohmann::json fit_fields(const ModeFit& fit);

struct IdentifyDriveRequest {
  std::string in;
  std::optional<std::string> time_column, command_column, velocity_column;  // default: columns 1, 2, 3
  CsvDialect dialect{};                                                     // --delimiter, --decimal
  std::size_t max_rows = limits::log_rows;                                  // --max-rows
};
Report identify_drive_report(const IdentifyDriveRequest& request);

}  // namespace posicast::cli
