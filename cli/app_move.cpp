// The move subcommand: a point-to-point move through the drive (cli/commands/move.hpp).
#include "commands/move.hpp"
#include "options.hpp"
#include "subcommand.hpp"

namespace posicast::cli {

void add_move_commands(CLI::App& app, Execution mode_) {
  struct MoveOpts {
    ModeOptions mode;
    ShaperOptions shaper;
    DriveOptions drive;
    MoveRequest r;
  };
  subcommand<MoveOpts>(
      app, mode_, "move",
      "a point-to-point move from rest to rest, shaped and through the drive: residual sway and where it stops",
      [](CLI::App& sub, MoveOpts& o) {
        o.mode.add(sub);
        sub.add_option("--distance", o.r.p2p.distance, "the distance X to travel (signed, != 0)")
            ->transform(number(check::finite))
            ->required();
        sub.add_option("--speed", o.r.p2p.speed, "the cruise speed H (> 0): the velocity command's height")
            ->transform(number(check::positive))
            ->required();
        sub.add_option("--accel", o.r.p2p.accel, "ramp the command at this acceleration (> 0); default: stepped speed")
            ->transform(number(check::positive));
        o.shaper.add(sub);
        o.drive.add(sub);
        auto* out = sub.add_option("--out", o.r.out, "CSV of the profile: t, command, shaped, velocity, position");
        sub.add_option("--dt", o.r.dt, "the profile's time step (s); default: 2001 rows to 2 periods after it settles")
            ->transform(number(check::positive))
            ->needs(out);
      },
      [](const MoveOpts& o) {
        MoveRequest r = o.r;
        r.mode = o.mode.mode();
        r.shaper = o.shaper.spec(r.mode);
        r.drive = o.drive.drive;
        return move_report(r);
      });
}

}  // namespace posicast::cli
