/* The printing that example 01 and its C++ twin (tests/c/example_reference.cpp) share, so that
 * their outputs compare byte for byte and only the numbers can differ. C99 and C++. */
#ifndef POSICAST_EXAMPLE_REPORT_H
#define POSICAST_EXAMPLE_REPORT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static inline void report_impulses(const char* family, double freq_hz, double zeta, const double* t, const double* a,
                                   size_t n) {
  size_t i;
  printf("%s shaper for %.17g Hz, zeta %.17g: %zu impulses\n", family, freq_hz, zeta, n);
  for (i = 0; i < n; ++i) printf("  t = %.17g s  a = %.17g\n", t[i], a[i]);
}

static inline void report_taps(double dt, const size_t* delays, const double* gains, size_t n) {
  size_t i;
  printf("taps at dt = %.17g s (split placement): %zu\n", dt, n);
  for (i = 0; i < n; ++i) printf("  delay %zu  gain %.17g\n", delays[i], gains[i]);
}

/* FNV-1a over the bits of every sample: any difference in any bit shows. */
static inline uint64_t report_hash(uint64_t h, const double* x, size_t n) {
  size_t i, b;
  for (i = 0; i < n; ++i) {
    unsigned char bytes[sizeof(double)];
    memcpy(bytes, &x[i], sizeof bytes);
    for (b = 0; b < sizeof bytes; ++b) h = (h ^ bytes[b]) * UINT64_C(1099511628211);
  }
  return h;
}

/* A few samples of the shaped command and of the motor, then a checksum of all of them. */
static inline void report_stream(const double* shaped, const double* motor, size_t n) {
  static const size_t at[] = {0, 1, 1000, 1999, 2000, 2001, 2002, 2999};
  double sum = 0.0;
  size_t i;
  printf("%zu samples of a unit step: k, shaped, motor\n", n);
  for (i = 0; i < sizeof at / sizeof at[0]; ++i)
    if (at[i] < n) printf("  %zu  %.17g  %.17g\n", at[i], shaped[at[i]], motor[at[i]]);
  for (i = 0; i < n; ++i) sum += motor[i];
  printf("checksum: motor sum %.17g, fnv1a %016llx\n", sum,
         (unsigned long long)report_hash(report_hash(UINT64_C(14695981039346656037), shaped, n), motor, n));
}

#endif /* POSICAST_EXAMPLE_REPORT_H */
