#pragma once
// The drive's blocks described once. drive_blocks holds one DriveBlock per alternative of Block
// (rt/actuator.hpp), in Block's order: its name, its parameters (symbol, unit, range, the Status
// for a value outside it, the Drive field that holds it) and how the CLI and Python spell it. The
// blocks' make() check their parameters against it, block_name() reads it, and the CLI's drive
// options, Python's drive keywords, the C posicast_drive conversion and the property battery
// (tests/rt/test_drive_blocks.cpp) are generated from it or checked against it. The per-sample
// operation is the block's operator() or its stage in ChainStream (rt/chain_stream.hpp), the
// exact one on piecewise-linear commands analysis/exact_chain.hpp's exact_output(); `form` says
// which of those the block has and where the two agree.
// Contract: constexpr data and noexcept lookups, no allocation.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "posicast/rt/status.hpp"

namespace posicast {

// The drive between shaper and plant, each block optional: the controller's inverse dead-zone
// (d_m, eq. 25), the motor's dead-zone (d), its rate limit (units/s), and beyond the paper its
// speed limit (saturation), a dead-zone wider on one side, and backlash. Plain input struct, built
// by name (Drive{.deadzone = 0.2, .rate_limit = 3.0}); each field's name is also its JSON key and
// its posicast_drive field (with has_<name>) in the C API.
// (Every field initialized, so that a Drive built by name warns of nothing missing.)
struct Drive {
  std::optional<double> inverse = std::nullopt;
  std::optional<double> deadzone = std::nullopt;  // d; with deadzone_negative, the positive side's width
  std::optional<double> rate_limit = std::nullopt;
  std::optional<double> saturation = std::nullopt;         // the speed limit, > 0
  std::optional<double> deadzone_negative = std::nullopt;  // the negative side's width (no deadzone: 0 positive)
  std::optional<double> backlash = std::nullopt;           // the backlash (play) half-width b
};

// The drive's blocks, each Block's alternative of the same index.
enum class BlockKind : unsigned char {
  deadzone,
  inverse_deadzone,
  saturation,
  rate_limit,
  asymmetric_deadzone,
  backlash
};

// What a block does to a sample, and so its sampled and exact forms.
enum class BlockForm : unsigned char {
  odd_static,   // memoryless, odd and monotone: an OddMap in ChainStream, a StaticMap exactly
  sign_static,  // memoryless, monotone, keeps signs but not odd: a SignMap, a StaticMap exactly
  slew,         // a rate limiter: its sample k is the exact output for the held input at t_k + dt
  play,         // rate-independent with state (backlash): exact at the samples of a held or linear input
};

struct BlockParameter {
  std::string_view symbol;         // the block's accessor for it: "d", "d_m", "limit", "rate", "d_pos", "d_neg", "b"
  std::string_view quantity;       // what it is: "width", "limit", "rate"
  std::string_view metavar;        // in a CLI value of several numbers (A:B): "DPOS"
  std::string_view unit;           // "command units" or "command units/s"
  bool (*valid)(double) noexcept;  // the range make() accepts
  std::string_view expected;       // that range for people ("must be <expected>, got x")
  Status invalid;                  // make()'s Status for a value outside it
  std::string_view field;          // the Drive field that holds it (its JSON key and C field)
  std::optional<double> Drive::*member;
  std::optional<double> identity;  // the value at which the block is the identity, if any
};

struct DriveBlock {
  BlockKind kind;
  std::string_view name;     // block_name(): the CLI's column name
  std::string_view option;   // the CLI option; blocks that share one take it as 1 number or as A:B
  std::string_view keyword;  // the Python keyword: a number, or a pair for two parameters
  std::string_view help;     // the CLI help of this form of the option
  std::string_view label;    // what a report calls it: "dead-zone", "rate limit"
  BlockForm form;
  std::size_t arity;  // parameters[0, arity) are used
  std::array<BlockParameter, 2> parameters;

  constexpr bool odd() const noexcept { return form != BlockForm::sign_static; }  // from rest, -u gives -y
};

namespace detail {
inline constexpr std::string_view kUnits = "command units";
inline constexpr BlockParameter width(std::string_view symbol, std::string_view metavar, Status invalid,
                                      std::string_view field, std::optional<double> Drive::*member) noexcept {
  return {symbol, "width", metavar, kUnits, valid::width, valid::width_expected, invalid, field, member, 0.0};
}
inline constexpr BlockParameter positive(std::string_view symbol, std::string_view quantity, std::string_view unit,
                                         Status invalid, std::string_view field,
                                         std::optional<double> Drive::*member) noexcept {
  return {symbol,  quantity, symbol, unit,        valid::positive, valid::positive_expected,
          invalid, field,    member, std::nullopt};
}
}  // namespace detail

inline constexpr std::array<DriveBlock, 6> drive_blocks{{
    {BlockKind::deadzone,
     "deadzone",
     "--deadzone",
     "deadzone",
     "dead-zone width d (command units)",
     "dead-zone",
     BlockForm::odd_static,
     1,
     {detail::width("d", "D", Status::bad_deadzone_width, "deadzone", &Drive::deadzone)}},
    {BlockKind::inverse_deadzone,
     "inverse_deadzone",
     "--inverse",
     "inverse",
     "inverse dead-zone with modeled width d_m, eq. (25)",
     "inverse dead-zone",
     BlockForm::odd_static,
     1,
     {detail::width("d_m", "DM", Status::bad_inverse_width, "inverse", &Drive::inverse)}},
    {BlockKind::saturation,
     "saturation",
     "--saturation",
     "saturation",
     "the drive's speed limit (command units), after the dead-zone, before the rate limit",
     "speed limit",
     BlockForm::odd_static,
     1,
     {detail::positive("limit", "limit", detail::kUnits, Status::bad_saturation_limit, "saturation",
                       &Drive::saturation)}},
    {BlockKind::rate_limit,
     "rate_limit",
     "--rate-limit",
     "rate_limit",
     "rate limit (command units per second)",
     "rate limit",
     BlockForm::slew,
     1,
     {detail::positive("rate", "rate", "command units/s", Status::bad_rate_limit, "rate_limit", &Drive::rate_limit)}},
    {BlockKind::asymmetric_deadzone,
     "asymmetric_deadzone",
     "--deadzone",
     "deadzone",
     "or DPOS:DNEG for a dead-zone of width DPOS for positive commands and DNEG for negative ones",
     "dead-zone",
     BlockForm::sign_static,
     2,
     {detail::width("d_pos", "DPOS", Status::bad_deadzone_positive, "deadzone", &Drive::deadzone),
      detail::width("d_neg", "DNEG", Status::bad_deadzone_negative, "deadzone_negative", &Drive::deadzone_negative)}},
    {BlockKind::backlash,
     "backlash",
     "--backlash",
     "backlash",
     "backlash (play) half-width b (command units), after the rate limit",
     "backlash",
     BlockForm::play,
     1,
     {detail::width("b", "B", Status::bad_backlash_width, "backlash", &Drive::backlash)}},
}};

constexpr const DriveBlock& drive_block(BlockKind kind) noexcept {
  return drive_blocks[static_cast<std::size_t>(kind)];
}
// A keyword (and its option) may set several blocks, one per count of numbers it is given: the
// dead-zone takes one (D), the asymmetric dead-zone two (DPOS:DNEG). The block `keyword` sets
// with `numbers` numbers, or null; and whether b is the first block of its keyword in the table.
constexpr const DriveBlock* drive_form(std::string_view keyword, std::size_t numbers) noexcept {
  for (const DriveBlock& b : drive_blocks)
    if (b.keyword == keyword && b.arity == numbers) return &b;
  return nullptr;
}
constexpr bool first_form(const DriveBlock& b) noexcept {
  for (const DriveBlock& a : drive_blocks)
    if (a.keyword == b.keyword) return &a == &b;
  return false;
}

// The order in which make_drive_chain (rt/actuator.hpp) puts the blocks a Drive has.
inline constexpr std::array<BlockKind, 6> chain_order{BlockKind::inverse_deadzone,    BlockKind::deadzone,
                                                      BlockKind::asymmetric_deadzone, BlockKind::saturation,
                                                      BlockKind::rate_limit,          BlockKind::backlash};

// Whether make_drive_chain builds block `kind` from the drive: a dead-zone whose sides differ is
// the asymmetric one, else the dead-zone (of width deadzone, or deadzone_negative alone).
constexpr bool drive_has(const Drive& drive, BlockKind kind) noexcept {
  const bool asymmetric = drive.deadzone_negative && *drive.deadzone_negative != drive.deadzone.value_or(0.0);
  if (kind == BlockKind::asymmetric_deadzone) return asymmetric;
  if (kind == BlockKind::deadzone) return !asymmetric && (drive.deadzone || drive.deadzone_negative);
  return (drive.*drive_blocks[static_cast<std::size_t>(kind)].parameters[0].member).has_value();
}

static_assert([] {
  for (std::size_t i = 0; i < drive_blocks.size(); ++i)
    if (static_cast<std::size_t>(drive_blocks[i].kind) != i) return false;
  return true;
}());

}  // namespace posicast
