/* Example 1 (C99): the C interface as a controller uses it. At start-up it designs a ZV shaper
 * (and, to compare, a ZVD) for a 0.25 Hz sway with zeta 0.01, creates a shaper stream at
 * dt = 1 ms and a drive chain: the controller's inverse dead-zone 0.30 and, standing for the
 * motor, its dead-zone 0.25 (as example 02 of the C++ API does). Then the loop: a unit step
 * command in blocks of 250 samples (a PLC task of 250 ms), through the shaper and the chain,
 * allocation-free. It prints the impulses, the taps a PLC table would hold, some samples and a
 * checksum; tests/c/example_reference.cpp computes the same with the C++ API and must print
 * the same bytes. */
#include <stdio.h>

#include <posicast/c/posicast.h>

#include "report.h"

enum { MAX_IMPULSES = 16, MAX_TAPS = 2 * MAX_IMPULSES, SAMPLES = 3000, BLOCK = 250 };

/* 1 when the call succeeded, else says why (the way firmware would log it) and gives 0. */
static int ok(posicast_status status, const char* what) {
  if (status == POSICAST_OK) return 1;
  fprintf(stderr, "%s: %s (status %d)\n", what, posicast_status_message(status), (int)status);
  return 0;
}

int main(void) {
  const double freq_hz = 0.25, zeta = 0.01, dt = 1e-3;
  const posicast_shaper_type families[] = {POSICAST_SHAPER_ZVD, POSICAST_SHAPER_ZV}; /* the last is streamed */
  double t[MAX_IMPULSES], a[MAX_IMPULSES], gains[MAX_TAPS], command[BLOCK];
  static double shaped[SAMPLES], motor[SAMPLES];
  size_t i, k, n = 0, taps = 0, delays[MAX_TAPS];
  posicast_shaper_stream* shaper = NULL;
  posicast_chain_stream* chain = NULL;
  posicast_drive drive = posicast_no_drive();
  int good = 1;

  for (i = 0; i < sizeof families / sizeof families[0]; ++i) {
    if (!ok(posicast_design_shaper_hz(families[i], freq_hz, zeta, NULL, t, a, MAX_IMPULSES, &n), "design")) return 1;
    report_impulses(posicast_shaper_type_name(families[i]), freq_hz, zeta, t, a, n);
  }
  if (!ok(posicast_shaper_stream_create(t, a, n, dt, POSICAST_PLACEMENT_SPLIT, &shaper), "shaper stream")) return 1;
  if (!ok(posicast_shaper_stream_taps(shaper, delays, gains, MAX_TAPS, &taps), "taps")) good = 0;
  else report_taps(dt, delays, gains, taps);

  drive.has_inverse = 1;
  drive.inverse = 0.30; /* the controller's inverse dead-zone, eq. (25) */
  drive.has_deadzone = 1;
  drive.deadzone = 0.25; /* the motor's own dead-zone */
  good = good && ok(posicast_chain_stream_create(&drive, dt, &chain), "drive chain");

  for (k = 0; good && k < SAMPLES; k += BLOCK) { /* the real-time part: no allocation */
    for (i = 0; i < BLOCK; ++i) command[i] = 1.0;
    good = ok(posicast_shaper_stream_process(shaper, command, shaped + k, BLOCK), "shape") &&
           ok(posicast_chain_stream_process(chain, shaped + k, motor + k, BLOCK), "drive");
  }
  if (good) report_stream(shaped, motor, SAMPLES);
  posicast_chain_stream_destroy(chain);
  posicast_shaper_stream_destroy(shaper);
  return good ? 0 : 1;
}
