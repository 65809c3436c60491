/* Example 2 (C99): what the C interface does with bad calls. Nothing aborts and nothing is
 * thrown: each call returns a posicast_status, posicast_status_message() says what was wrong,
 * and the outputs stay as they were. It also shows the size query: capacity 0 gives
 * POSICAST_BUFFER_TOO_SMALL and the number of impulses needed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <posicast/c/posicast.h>

static int failures = 0;

static void expect(const char* call, posicast_status got, posicast_status want) {
  printf("%-40s -> %3d: %s\n", call, (int)got, posicast_status_message(got));
  if (got != want) {
    printf("  expected %d: %s\n", (int)want, posicast_status_message(want));
    ++failures;
  }
}

int main(void) {
  double t[4], a[4], y = 0.0, *times, *amplitudes;
  size_t n = 0;
  posicast_shaper_stream* shaper = NULL;
  posicast_chain_stream* chain = NULL;
  posicast_drive drive = posicast_no_drive();

  expect("design zv, zeta 1.5", posicast_design_shaper_hz(POSICAST_SHAPER_ZV, 0.25, 1.5, NULL, t, a, 4, &n),
         POSICAST_BAD_ZETA);
  expect("design zv, wn NaN", posicast_design_shaper(POSICAST_SHAPER_ZV, nan(""), 0.0, NULL, t, a, 4, &n),
         POSICAST_BAD_WN);
  expect("design type 42", posicast_design_shaper((posicast_shaper_type)42, 1.0, 0.0, NULL, t, a, 4, &n),
         POSICAST_BAD_ENUM);
  expect("design without count", posicast_design_shaper(POSICAST_SHAPER_ZV, 1.0, 0.0, NULL, t, a, 4, NULL),
         POSICAST_NULL_ARGUMENT);

  /* How many impulses? Ask with capacity 0, then allocate exactly that (at start-up). */
  expect("design zvdd, capacity 0",
         posicast_design_shaper_hz(POSICAST_SHAPER_ZVDD, 0.25, 0.01, NULL, NULL, NULL, 0, &n),
         POSICAST_BUFFER_TOO_SMALL);
  printf("  zvdd needs %zu impulses\n", n);
  times = malloc(n * sizeof *times);
  amplitudes = malloc(n * sizeof *amplitudes);
  if (times == NULL || amplitudes == NULL) return 1;
  expect("design zvdd, capacity n",
         posicast_design_shaper_hz(POSICAST_SHAPER_ZVDD, 0.25, 0.01, NULL, times, amplitudes, n, &n), POSICAST_OK);

  expect("shaper stream, dt 0",
         posicast_shaper_stream_create(times, amplitudes, n, 0.0, POSICAST_PLACEMENT_SPLIT, &shaper), POSICAST_BAD_DT);
  expect("shaper stream, 0 impulses",
         posicast_shaper_stream_create(times, amplitudes, 0, 1e-3, POSICAST_PLACEMENT_SPLIT, &shaper),
         POSICAST_BAD_SIZE);
  expect("shaper stream, dt 1e-12",
         posicast_shaper_stream_create(times, amplitudes, n, 1e-12, POSICAST_PLACEMENT_SPLIT, &shaper),
         POSICAST_HISTORY_TOO_LONG);
  printf("  handle still %s\n", shaper == NULL ? "NULL" : "set");
  expect("step on a NULL handle", posicast_shaper_stream_step(NULL, 1.0, &y), POSICAST_NULL_ARGUMENT);

  drive.has_deadzone = 1;
  drive.deadzone = -1.0;
  expect("drive, dead-zone -1", posicast_chain_stream_create(&drive, 1e-3, &chain), POSICAST_BAD_DEADZONE_WIDTH);
  expect("drive NULL", posicast_chain_stream_create(NULL, 1e-3, &chain), POSICAST_NULL_ARGUMENT);
  posicast_chain_stream_destroy(chain); /* still NULL: a no-op */

  free(times);
  free(amplitudes);
  printf("error codes: %s\n", failures == 0 && shaper == NULL && chain == NULL ? "ok" : "UNEXPECTED");
  return failures == 0 ? 0 : 1;
}
