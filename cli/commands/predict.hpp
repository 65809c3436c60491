#pragma once
// posicast predict: the residual vibration a move leaves through the drive, three ways (the
// exact R-value, the exact simulation of G and the paper's closed form where it has one).
#include <string>
#include <variant>
#include <vector>

#include "commands/design.hpp"
#include "commands/modal.hpp"
#include "commands/report.hpp"

namespace posicast::cli {

struct StepCommand {
  double H = 1.0;  // a step of height H at t = 0
};
struct FileCommand {
  std::string path;  // CSV: a header, then rows t,u
  Interp interp = Interp::hold;
  CsvColumns columns{};  // --time-column, --column
};

struct PredictRequest {
  Mode mode{1.0};
  ShaperSpec shaper{ShaperType::zv};  // designed for `mode` unless its modes say otherwise
  std::variant<StepCommand, FileCommand> command;
  DriveAndPlant drive;
  RangeBox ranges{};   // when any is given, also the worst |R|/H over them (analysis/box_design.hpp)
  PlantModes modes{};  // a plant of several modes (mode: the lowest): each one's residual too
};
Report predict_report(const PredictRequest& request);
// The fields of predict --json for a move and its prediction (also Python's predict()): the move,
// H, K, the R-value, the closed form, the simulation, and the residual in the plant's units
// ("sway" |R| / w_d for the crane, "residual_amplitude" for the oscillator).
nlohmann::json prediction_json(const Move& move, const Prediction& prediction);
// What the numbers alone do not say (JSON "notes", a "note:" line each in the text): a drive that
// passes nothing (Prediction::passes_nothing: |R| = 0 because the plant never moves).
std::vector<std::string> prediction_notes(const Move& move, const Prediction& prediction);
// The request as the library's Move: the shaper designed (shaper_for), the command read (or the
// step made), the drive resolved.
Move move_of(const PredictRequest& request);

// The CSV rows as a piecewise-linear command (throws Error naming file:line on bad rows).
PiecewiseLinear read_command(const FileCommand& file);

}  // namespace posicast::cli
