/* test_blocks_pid.c: pid in closed loop (limits, anti-windup) against closed forms; rerun
 * determinism of a model using every block of this group. */
#include "testlib.h"
#include "testsim.h"

/* Setpoint 1, plant y' = u (an integrator), PI controller Kp = 2, Ki = 1 with extra params. */
static const char *loop_xml =
    "<diagram format='1'><solver step='0.01' stop='20'/>"
    "<block name='r' type='constant'><param name='value' value='1'/></block>"
    "<block name='e' type='sum'><param name='signs' value='+-'/></block>"
    "<block name='c' type='pid'><param name='Kp' value='2'/><param name='Ki' value='1'/>%s</block>"
    "<block name='y' type='integrator'/>"
    "<wire from='r' to='e.u1'/><wire from='y' to='e.u2'/><wire from='e' to='c.e'/>"
    "<wire from='c' to='y.u'/></diagram>";

typedef struct loop_run {
  double overshoot; /* max y - 1 */
  double t_peak;
  double desat;     /* first time the output is clearly below 0.5 */
  double err_free;  /* unlimited: max |y - closed form| */
  double err_clamp; /* clamping: max |y - closed form| after the limited phase */
  double y1, y24, y15, y_end, u_end;
  int ok;
} loop_run;

/* unlimited closed loop: Y/R = (2s + 1)/(s + 1)^2 */
static double free_y(double t) { return 1 - exp(-t) + t * exp(-t); }
/* clamping with upper 0.5: y = t/2 while limited (integral frozen at 0) until 2(1 - y) = 0.5
 * at t = 1.5; from there (y = 0.75, I = 0) the critically damped loop gives
 * 1 - y = 0.25 (1 - tau) exp(-tau), tau = t - 1.5 */
static double clamp_y(double t) {
  if (t <= 1.5) return t / 2;
  double tau = t - 1.5;
  return 1 - 0.25 * (1 - tau) * exp(-tau);
}

static loop_run run_loop(const char *extra) {
  loop_run L = {0};
  char xml[2048];
  snprintf(xml, sizeof xml, loop_xml, extra);
  ts_sim *s = ts_load_ok(xml);
  if (!s) return L;
  int y = ts_trace(s, "y", 0), u = ts_trace(s, "c", 0);
  if (ts_run_ok(s)) {
    L.ok = 1;
    L.overshoot = -1;
    L.desat = -1;
    for (long k = 0; k < s->n; k++) {
      double t = s->t[k];
      if (s->v[y][k] - 1 > L.overshoot) L.overshoot = s->v[y][k] - 1, L.t_peak = t;
      if (L.desat < 0 && s->v[u][k] < 0.5 - 1e-12) L.desat = t;
      L.err_free = tl_worst(L.err_free, fabs(s->v[y][k] - free_y(t)));
      if (t >= 1.5) L.err_clamp = tl_worst(L.err_clamp, fabs(s->v[y][k] - clamp_y(t)));
    }
    L.y1 = ts_at(s, y, 1);
    L.y15 = ts_at(s, y, 1.5);
    L.y24 = ts_at(s, y, 2.4);
    L.y_end = ts_last(s, y);
    L.u_end = ts_last(s, u);
  }
  ts_free(s);
  return L;
}

static void test_pid_loop(void) {
  /* no limits: the linear closed loop, overshoot exp(-2) at t = 2 */
  loop_run F = run_loop("");
  CHECK(F.ok);
  CHECK(F.err_free < 5e-10);
  CHECK_NEAR(F.overshoot, exp(-2), 5e-10);
  CHECK_NEAR(F.t_peak, 2, 1e-9);
  CHECK(F.desat > 0); /* (u starts at 2 and decays) */

  /* output limited to [-0.5, 0.5] without anti-windup: y = t/2 while limited, the integral
   * winds up to t - t^2/4 and the output stays limited until 2 - t^2/4 = 0.5, t = sqrt(6) */
  loop_run N = run_loop("<param name='lower' value='-0.5'/><param name='upper' value='0.5'/>");
  CHECK(N.ok);
  CHECK_NEAR(N.y1, 0.5, 1e-13);
  CHECK_NEAR(N.y24, 1.2, 1e-12);
  CHECK_NEAR(N.desat, 2.45, 1e-9); /* first grid point past sqrt(6) = 2.4495 */
  CHECK(N.overshoot > 0.5 * sqrt(6) - 1); /* already 0.2247 when the output comes off the limit */
  CHECK(fabs(N.y_end - 1) < 1e-6);

  /* clamping: the integral stays 0 while limited; off the limit at t = 1.5 (a major step:
   * the clamp mode switches exactly there), then linear */
  loop_run C = run_loop("<param name='lower' value='-0.5'/><param name='upper' value='0.5'/>"
                        "<param name='anti_windup' value='clamping'/>");
  CHECK(C.ok);
  CHECK_NEAR(C.y1, 0.5, 1e-13);
  CHECK_NEAR(C.y15, 0.75, 1e-13);
  CHECK_NEAR(C.desat, 1.51, 1e-9);
  CHECK(C.err_clamp < 2e-10);
  CHECK_NEAR(C.overshoot, 0.25 * exp(-2), 2e-10);
  CHECK_NEAR(C.t_peak, 3.5, 1e-9);
  CHECK(fabs(C.y_end - 1) < 1e-6);
  /* the difference anti-windup makes */
  CHECK(N.overshoot - C.overshoot > 0.3); /* 0.364 against 0.034 */

  /* back-calculation, Kb = 2/s: while limited, with e = 1 - t/2 and the unlimited output
   * u = 2e + I, I' = e + 2(0.5 - u), i.e. I' + 2I = 1.5t - 2: I = 0.75t - 1.375 + 1.375 exp(-2t)
   * and u = 0.625 - 0.25t + 1.375 exp(-2t), which falls below 0.5 between t = 1.10 and 1.11 */
  loop_run B = run_loop("<param name='lower' value='-0.5'/><param name='upper' value='0.5'/>"
                        "<param name='anti_windup' value='back_calculation'/>"
                        "<param name='Kb' value='2'/>");
  CHECK(B.ok);
  {
    /* first grid point where the unlimited output drops below 0.5 */
    double tb = -1;
    for (int k = 0; k < 1000 && tb < 0; k++) {
      double t = k * 0.01;
      if (0.625 - 0.25 * t + 1.375 * exp(-2 * t) < 0.5) tb = t;
    }
    CHECK(tb > 1 && tb < 2);
    CHECK_NEAR(B.desat, tb, 1e-9);
  }
  CHECK(B.overshoot < 1e-5); /* barely any with Kb = 2 */
  CHECK(fabs(B.y_end - 1) < 1e-6);
  CHECK(fabs(B.u_end) < 1e-5);
}

static void test_pid_terms(void) {
  /* derivative on a ramp e = t: Kd N s/(s + N) (1/s^2) = Kd (1 - exp(-N t)); with e = 1 from
   * the start the filter state starts at 0: a kick Kd*N, decaying as exp(-N t) */
  ts_sim *s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' stop='1'/>"
      "<block name='t' type='clock'/>"
      "<block name='one' type='constant'><param name='value' value='1'/></block>"
      "<block name='d' type='pid'><param name='Kp' value='0'/><param name='Kd' value='0.5'/>"
      "  <param name='N' value='10'/></block>"
      "<block name='k' type='pid'><param name='Kp' value='0'/><param name='Kd' value='0.5'/>"
      "  <param name='N' value='10'/></block>"
      "<block name='p' type='pid'><param name='Kp' value='3'/><param name='Ki' value='2'/>"
      "  <param name='I0' value='-1'/><param name='upper' value='4'/></block>"
      "<wire from='t' to='d.e'/><wire from='one' to='k.e'/><wire from='t' to='p.e'/>"
      "</diagram>");
  if (s) {
    int d = ts_trace(s, "d", 0), k = ts_trace(s, "k", 0), p = ts_trace(s, "p", 0);
    if (ts_run_ok(s)) {
      /* RK4 on f' = N(1 - f) multiplies 1 - f by R each step, exactly */
      const double z = -10 * 0.01, R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
      double md = 0, mk = 0, mr = 0, mp = 0;
      for (long i = 0; i < s->n; i++) {
        double t = s->t[i];
        md = tl_worst(md, fabs(s->v[d][i] - 0.5 * (1 - exp(-10 * t))));
        mk = tl_worst(mk, fabs(s->v[k][i] - 5 * exp(-10 * t)));
        mr = tl_worst(mr, fabs(s->v[k][i] - 5 * pow(R, (double)i)));
        /* 3t + (-1 + t^2), limited to 4 */
        mp = tl_worst(mp, fabs(s->v[p][i] - fmin(3 * t - 1 + t * t, 4)));
      }
      CHECK(s->v[k][0] == 5);
      CHECK(md < 3e-7); /* RK4's error at N*h = 0.1 */
      CHECK(mk < 3e-6);
      CHECK(mr < 1e-13);
      CHECK(mp < 1e-12);
    }
    ts_free(s);
  }

  /* a pure integral controller does not feed e through: u' = 1 - u closes a loop */
  s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' stop='3'/>"
      "<block name='r' type='constant'><param name='value' value='1'/></block>"
      "<block name='e' type='sum'><param name='signs' value='+-'/></block>"
      "<block name='c' type='pid'><param name='Kp' value='0'/><param name='Ki' value='1'/></block>"
      "<wire from='r' to='e.u1'/><wire from='c' to='e.u2'/><wire from='e' to='c.e'/></diagram>");
  if (s) {
    int c = ts_trace(s, "c", 0);
    if (ts_run_ok(s)) CHECK_NEAR(ts_last(s, c), 1 - exp(-3), 1e-10);
    ts_free(s);
  }
  CHECK_HAS(ts_error("<diagram format='1'>"
                     "<block name='r' type='constant'><param name='value' value='1'/></block>"
                     "<block name='e' type='sum'><param name='signs' value='+-'/></block>"
                     "<block name='c' type='pid'><param name='Ki' value='1'/></block>"
                     "<wire from='r' to='e.u1'/><wire from='c' to='e.u2'/>"
                     "<wire from='e' to='c.e'/></diagram>"),
            "algebraic loop through 2 blocks");

  /* reset (rising) at t = 1: I restarts from I0 after that step's output, and the derivative
   * filter from 0 (a second kick) */
  s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' stop='2'/>"
      "<block name='one' type='constant'><param name='value' value='1'/></block>"
      "<block name='st' type='step'><param name='time' value='1'/></block>"
      "<block name='c' type='pid'><param name='Kp' value='0'/><param name='Ki' value='1'/>"
      "  <param name='reset' value='rising'/></block>"
      "<block name='d' type='pid'><param name='Kp' value='0'/><param name='Kd' value='0.5'/>"
      "  <param name='N' value='10'/><param name='reset' value='rising'/></block>"
      "<wire from='one' to='c.e'/><wire from='st' to='c.reset'/>"
      "<wire from='one' to='d.e'/><wire from='st' to='d.reset'/></diagram>");
  if (s) {
    int c = ts_trace(s, "c", 0), d = ts_trace(s, "d", 0);
    if (ts_run_ok(s)) {
      const double z = -10 * 0.01, R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
      CHECK(ts_at(s, d, 0) == 5 && ts_at(s, d, 1) < 1e-3);
      CHECK_NEAR(ts_at(s, d, 1.01), 5 * R, 1e-13);
      CHECK_NEAR(ts_at(s, c, 0.99), 0.99, 1e-13);
      CHECK_NEAR(ts_at(s, c, 1), 1, 1e-13);
      CHECK_NEAR(ts_at(s, c, 1.01), 0.01, 1e-13);
      CHECK_NEAR(ts_last(s, c), 1, 1e-13);
    }
    ts_free(s);
  }

#define PID_ERR(params)                                                               \
  ts_error("<diagram format='1'>"                                                     \
           "<block name='z' type='constant'><param name='value' value='1'/></block>"  \
           "<block name='c' type='pid'>" params "</block><wire from='z' to='c.e'/></diagram>")
  CHECK_HAS(PID_ERR("<param name='lower' value='1'/><param name='upper' value='1'/>"),
            "block 'c' (pid): parameter 'lower': lower limit 1 is not below upper limit 1");
  CHECK_HAS(PID_ERR("<param name='Kd' value='1'/><param name='N' value='0'/>"),
            "parameter 'N': the derivative filter coefficient must be > 0");
  CHECK(strcmp(PID_ERR("<param name='Kd' value='0'/><param name='N' value='0'/>"), "") == 0);
  CHECK_HAS(PID_ERR("<param name='Kb' value='-1'/>"), "parameter 'Kb': must be >= 0");
  CHECK_HAS(PID_ERR("<param name='anti_windup' value='clamp'/>"), "parameter 'anti_windup'");
  CHECK_HAS(PID_ERR("<param name='reset' value='rising'/>"),
            "block 'c' (pid): reset is 'rising' but the reset input is not connected");
  CHECK_HAS(PID_ERR("<param name='I0' value='[1 2]'/>"), "parameter 'I0': 2 values for an input 1 wide");
}

/* every block of this group in one model */
static const char *all_xml =
    "<diagram format='1'><solver type='%s' step='0.01' start='-5' stop='5'/>"
    "<block name='st' type='step'><param name='time' value='-2'/></block>"
    "<block name='ra' type='ramp'><param name='slope' value='0.3'/><param name='start' value='-4'/></block>"
    "<block name='rl' type='rate_limiter'><param name='rising' value='0.4'/></block>"
    "<block name='re' type='relay'><param name='on' value='0.6'/><param name='off' value='0.2'/></block>"
    "<block name='tf' type='transfer_function'><param name='num' value='[1 3]'/>"
    "  <param name='den' value='[1 2 3]'/></block>"
    "<block name='lg' type='first_order_lag'><param name='tau' value='0.3'/></block>"
    "<block name='ud' type='unit_delay'><param name='sample_time' value='0.1'/></block>"
    "<block name='me' type='memory'/>"
    "<block name='e' type='sum'><param name='signs' value='+--'/></block>"
    "<block name='c' type='pid'><param name='Kp' value='1'/><param name='Ki' value='2'/>"
    "  <param name='Kd' value='0.1'/><param name='upper' value='1.5'/>"
    "  <param name='lower' value='-1.5'/><param name='anti_windup' value='clamping'/></block>"
    "<wire from='st' to='rl'/><wire from='ra' to='re'/><wire from='rl' to='e.u1'/>"
    "<wire from='re' to='e.u3'/><wire from='lg' to='e.u2'/><wire from='e' to='c.e'/>"
    "<wire from='c' to='tf'/><wire from='tf' to='ud'/><wire from='ud' to='me'/>"
    "<wire from='me' to='lg'/></diagram>";

static void test_rerun(void) {
  static const char *const sig[] = {"st", "ra", "rl", "re", "tf", "lg", "ud", "me", "c"};
  const int ns = BD_COUNT(sig);
  const char *solvers[] = {"rk4", "rkf45"};
  for (int v = 0; v < 2; v++) {
    char xml[4096];
    snprintf(xml, sizeof xml, all_xml, solvers[v]);
    ts_sim *a = ts_load_ok(xml);
    if (!a) continue;
    for (int i = 0; i < ns; i++) CHECK(ts_trace(a, sig[i], 0) == i);
    if (ts_run_ok(a)) {
      long n = a->n;
      double *first[9];
      for (int i = 0; i < ns; i++) {
        first[i] = malloc(sizeof(double) * (size_t)n);
        memcpy(first[i], a->v[i], sizeof(double) * (size_t)n);
      }
      /* the loop is live: the controller output moves and the relay switches */
      CHECK(n == 1001);
      CHECK(a->v[8][0] != a->v[8][n - 1]);
      CHECK(a->v[3][0] == 0 && a->v[3][n - 1] == 1);
      if (ts_run_ok(a)) {
        int same = a->n == n;
        for (int i = 0; i < ns && same; i++)
          same = memcmp(first[i], a->v[i], sizeof(double) * (size_t)n) == 0;
        CHECK(same);
      }
      for (int i = 0; i < ns; i++) free(first[i]);
    }
    ts_free(a);
  }
}

int main(void) {
  test_pid_loop();
  test_pid_terms();
  test_rerun();
  return tl_done("test_blocks_pid");
}
