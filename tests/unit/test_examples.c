/* test_examples.c: the diagrams in diagrams/examples against analytic solutions and energy
 * balances: PI control with pole-zero cancellation, a damped oscillator, a clutch that slips,
 * locks, unlocks and locks again between two inertias. */
#include "testlib.h"
#include "testsim.h"

static void pid_first_order(void) {
  ts_sim *s = ts_load_file("diagrams/examples/pid_first_order.xml", NULL);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "%s\n", ts_last_error);
    return;
  }
  int y = ts_trace(s, "plant", 0), u = ts_trace(s, "controller", 0);
  CHECK(ts_run(s) == 0);
  /* closed loop K*Kp/(tau s + K*Kp): tau_cl = 2 / (1.5 * 2) s, step of 1 at t = 1 s */
  const double tau_cl = 2.0 / 3.0;
  double worst = 0;
  for (long k = 0; k < s->n; k++) {
    double t = s->t[k], ref = t < 1 ? 0 : 1 - exp(-(t - 1) / tau_cl);
    worst = tl_worst(worst, fabs(s->v[y][k] - ref));
  }
  CHECK(worst < 1e-8);
  /* the controller output is what the plant needs for that y: u = (tau y' + y) / K
   * = (1 + (tau / tau_cl - 1) exp(-(t - 1) / tau_cl)) / K, starting at Kp = 2 */
  double uworst = 0;
  for (long k = 0; k < s->n; k++) {
    double t = s->t[k];
    if (t < 1) continue;
    double ref = (1 + (2.0 / tau_cl - 1) * exp(-(t - 1) / tau_cl)) / 1.5;
    uworst = tl_worst(uworst, fabs(s->v[u][k] - ref));
  }
  CHECK(uworst < 1e-8);
  CHECK_NEAR(ts_at(s, u, 1.0), 2.0, 1e-12);
  ts_free(s);
}

static void mass_spring_damper(void) {
  ts_sim *s = ts_load_file("diagrams/examples/mass_spring_damper.xml", NULL);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "%s\n", ts_last_error);
    return;
  }
  int x = ts_trace(s, "x", 0), e = ts_trace(s, "e_total", 0), d = ts_trace(s, "e_damp", 0);
  CHECK(ts_run(s) == 0);
  const double m = 1, k = 4 * M_PI * M_PI, c = 0.5, x0 = 0.1;
  const double w = sqrt(k / m), z = c / (2 * sqrt(k * m)), wd = w * sqrt(1 - z * z);
  double worst = 0, eworst = 0;
  const double e0 = 0.5 * k * x0 * x0;
  for (long i = 0; i < s->n; i++) {
    double t = s->t[i];
    double ref = x0 * exp(-z * w * t) * (cos(wd * t) + z / sqrt(1 - z * z) * sin(wd * t));
    worst = tl_worst(worst, fabs(s->v[x][i] - ref));
    eworst = tl_worst(eworst, fabs(s->v[e][i] - e0) / e0);
  }
  CHECK(worst < 1e-10);
  CHECK(eworst < 1e-9); /* energy balance closes */
  CHECK(ts_last(s, d) > 0.95 * e0); /* most of it dissipated after 10 s */
  ts_free(s);
}

static void clutch_two_inertia(void) {
  ts_sim *s = ts_load_file("diagrams/examples/clutch_two_inertia.xml", NULL);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "%s\n", ts_last_error);
    return;
  }
  int lk = ts_trace(s, "clutch.locked", 0), we = ts_trace(s, "clutch.w", 0),
      wl = ts_trace(s, "load.w", 0), W = ts_trace(s, "engine.E", 0),
      Ec = ts_trace(s, "clutch.E", 0), Ed = ts_trace(s, "load.E", 0),
      K1 = ts_trace(s, "engine.KE", 0), K2 = ts_trace(s, "load.KE", 0);
  CHECK(ts_run(s) == 0);
  /* lock / unlock events: slipping from the start, locking while the capacity is on,
   * unlocking when it is released at 4.0-4.2 s, locking again after 6 s */
  double t_lock[4];
  int nev = 0;
  for (long i = 1; i < s->n && nev < 4; i++)
    if (s->v[lk][i] != s->v[lk][i - 1]) t_lock[nev++] = s->t[i];
  CHECK(nev == 3);
  if (nev == 3) {
    CHECK(t_lock[0] > 1.5 && t_lock[0] < 2.0);  /* lock */
    CHECK(t_lock[1] > 4.0 && t_lock[1] < 4.2);  /* unlock as the capacity falls */
    CHECK(t_lock[2] > 6.5 && t_lock[2] < 7.5);  /* lock again */
  }
  /* locked: one speed; slipping before the first lock */
  CHECK_NEAR(ts_at(s, we, 3.0), ts_at(s, wl, 3.0), 1e-9);
  CHECK(ts_at(s, we, 1.0) - ts_at(s, wl, 1.0) > 100);
  /* energy: engine work = kinetic energy gained + clutch loss + drag loss */
  const double w0 = 1000 * 2 * M_PI / 60, ke0 = 0.5 * 0.25 * w0 * w0;
  double worst = 0;
  for (long i = 0; i < s->n; i++) {
    double bal = s->v[W][i] - (s->v[K1][i] + s->v[K2][i] - ke0 + s->v[Ec][i] + s->v[Ed][i]);
    worst = tl_worst(worst, fabs(bal));
  }
  CHECK(worst < 1e-6 * ts_last(s, W));
  CHECK(ts_last(s, Ec) > 0); /* slip dissipates */
  ts_free(s);
}

int main(void) {
  pid_first_order();
  mass_spring_damper();
  clutch_two_inertia();
  return tl_done("test_examples");
}
