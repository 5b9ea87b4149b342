/* test_nan_check.c: the tests' signal checks fail on NaN: tl_worst, tl_max and tl_min on a NaN
 * series and on a simulated NaN signal (fmax, which they replace, lets both pass). */
#include "testblk.h"
#include "testlib.h"
#include "testsim.h"

/* A check over a series y against ref, as the tests write it: 1 when it passes. */
static int passes_worst(const double *y, const double *ref, long n, double tol) {
  double worst = 0;
  for (long k = 0; k < n; k++) worst = tl_worst(worst, fabs(y[k] - ref[k]));
  return worst < tol;
}

/* The same check with fmax, which drops NaN: the bug the helpers fix. */
static int passes_fmax(const double *y, const double *ref, long n, double tol) {
  double worst = 0;
  for (long k = 0; k < n; k++) worst = fmax(worst, fabs(y[k] - ref[k]));
  return worst < tol;
}

static void series(void) {
  const double ref[5] = {0, 1, 2, 3, 4}, good[5] = {0, 1, 2, 3, 4 + 1e-12};
  const double one[5] = {0, 1, NAN, 3, 4}, all[5] = {NAN, NAN, NAN, NAN, NAN};
  CHECK(passes_worst(good, ref, 5, 1e-9));
  CHECK(!passes_worst(one, ref, 5, 1e-9));  /* one NaN sample fails */
  CHECK(!passes_worst(all, ref, 5, 1e-9));  /* NaN everywhere fails */
  CHECK(!passes_worst(ref, all, 5, 1e-9));  /* so does a NaN reference */
  CHECK(passes_fmax(all, ref, 5, 1e-9));    /* where fmax let it pass */
  CHECK(isinf(tl_worst(0, NAN)) && isinf(tl_worst(NAN, 1)) && tl_worst(1, 2) == 2);
  /* extremes of a signal: NaN once a value is NaN, so bounds on either side fail */
  double hi = -INFINITY, lo = INFINITY;
  for (int k = 0; k < 5; k++) {
    hi = tl_max(hi, one[k]);
    lo = tl_min(lo, one[k]);
  }
  CHECK(isnan(hi) && isnan(lo));
  CHECK(!(hi < 10) && !(hi > -10) && !(lo < 10) && !(lo > -10));
  CHECK(tl_max(1, 2) == 2 && tl_min(1, 2) == 1);
}

/* A simulated signal that is NaN at every step (0 / 0) fails the check against 0. */
static void simulated(void) {
  ts_sim *s = ts_load(TB_DIAGRAM("step='0.1' stop='1'", TB_NAN("q")));
  CHECK(s != NULL);
  if (!s) return;
  const int q = ts_trace(s, "q", 0);
  CHECK(ts_run(s) == 0);
  CHECK(s->n == 11);
  double worst = 0, old = 0;
  for (long k = 0; k < s->n; k++) {
    worst = tl_worst(worst, fabs(s->v[q][k] - 0));
    old = fmax(old, fabs(s->v[q][k] - 0));
  }
  CHECK(!(worst < 1e-9) && isinf(worst));
  CHECK(old < 1e-9); /* the old check passed a NaN signal */
  ts_free(s);
}

int main(void) {
  series();
  simulated();
  return tl_done("test_nan_check");
}
