/* testlib.h: minimal assertion helpers for the unit test programs (exit 1 on any failure). */
#ifndef TESTLIB_H
#define TESTLIB_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int tl_failures = 0, tl_checks = 0;

#define CHECK(cond)                                                                   \
  do {                                                                                \
    tl_checks++;                                                                      \
    if (!(cond)) {                                                                    \
      tl_failures++;                                                                  \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);       \
    }                                                                                 \
  } while (0)

/* |a - b| <= tol */
#define CHECK_NEAR(a, b, tol)                                                         \
  do {                                                                                \
    double a_ = (a), b_ = (b), t_ = (tol);                                            \
    tl_checks++;                                                                      \
    if (!(fabs(a_ - b_) <= t_)) {                                                     \
      tl_failures++;                                                                  \
      fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.17g, %s = %.17g, tol %g\n",   \
              __FILE__, __LINE__, #a, a_, #b, b_, t_);                                \
    }                                                                                 \
  } while (0)

/* s contains sub */
#define CHECK_HAS(s, sub)                                                             \
  do {                                                                                \
    const char *s_ = (s), *u_ = (sub);                                                \
    tl_checks++;                                                                      \
    if (!s_ || !strstr(s_, u_)) {                                                     \
      tl_failures++;                                                                  \
      fprintf(stderr, "%s:%d: CHECK_HAS failed: '%s' not in '%s'\n", __FILE__,        \
              __LINE__, u_, s_ ? s_ : "(null)");                                      \
    }                                                                                 \
  } while (0)

/* NaN-aware running extremes, for checks over a recorded signal. fmax(worst, NaN) is worst and
 * a comparison with NaN is false, so `worst = fmax(worst, fabs(y - ref))` let a signal that is
 * NaN everywhere pass `CHECK(worst < tol)`; use these instead.
 * tl_worst: the larger error, +INFINITY once an error (or worst) is NaN: `worst < tol` fails.
 * tl_max, tl_min: the larger/smaller value, NaN once a value is NaN: every comparison fails. */
static inline double tl_worst(double worst, double err) {
  return isnan(worst) || isnan(err) ? INFINITY : err > worst ? err : worst;
}
static inline double tl_max(double m, double x) { return isnan(m) || isnan(x) ? NAN : x > m ? x : m; }
static inline double tl_min(double m, double x) { return isnan(m) || isnan(x) ? NAN : x < m ? x : m; }

static inline int tl_done(const char *name) {
  printf("%s: %d checks, %d failed\n", name, tl_checks, tl_failures);
  return tl_failures ? 1 : 0;
}

#endif
