/* test_blocks_dynamic.c: transfer_function, first_order_lag, unit_delay and memory against
 * analytic solutions and exact sequences. */
#include "testlib.h"
#include "testsim.h"

/* largest |trace i - f(t)| over the run */
static double max_err(const ts_sim *s, int i, double (*f)(double)) {
  double m = 0;
  for (long k = 0; k < s->n; k++) m = tl_worst(m, fabs(s->v[i][k] - f(s->t[k])));
  return m;
}

/* 1/(s^2 + 2 z w s + w^2) with z = 0.5, w = 2: unit step response */
static double second_order(double t) {
  const double z = 0.5, w = 2, wd = w * sqrt(1 - z * z);
  return (1 - exp(-z * w * t) * (cos(wd * t) + z / sqrt(1 - z * z) * sin(wd * t))) / (w * w);
}
/* 1/(s + 1)^3 */
static double third_order(double t) { return 1 - exp(-t) * (1 + t + t * t / 2); }
/* (s + 1)/(s + 2) */
static double biproper(double t) { return 0.5 + 0.5 * exp(-2 * t); }
/* 1/(s + 1) in a unity negative feedback loop: 1/(s + 2) */
static double closed_loop(double t) { return 0.5 * (1 - exp(-2 * t)); }

static void test_transfer_function(void) {
  ts_sim *s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' stop='10'/>"
      "<block name='one' type='constant'><param name='value' value='1'/></block>"
      "<block name='h2' type='transfer_function'><param name='num' value='1'/>"
      "  <param name='den' value='[1 2 4]'/></block>"
      /* the same, scaled and with leading zeros: normalised by den's leading coefficient */
      "<block name='h2s' type='transfer_function'><param name='num' value='[0 0 3]'/>"
      "  <param name='den' value='[0 3 6 12]'/></block>"
      "<block name='h3' type='transfer_function'><param name='num' value='1'/>"
      "  <param name='den' value='[1 3 3 1]'/></block>"
      "<block name='hb' type='transfer_function'><param name='num' value='[1 1]'/>"
      "  <param name='den' value='[1 2]'/></block>"
      "<block name='k' type='transfer_function'><param name='num' value='6'/>"
      "  <param name='den' value='2'/></block>"
      "<wire from='one' to='h2'/><wire from='one' to='h2s'/><wire from='one' to='h3'/>"
      "<wire from='one' to='hb'/><wire from='one' to='k'/></diagram>");
  if (s) {
    int h2 = ts_trace(s, "h2", 0), h2s = ts_trace(s, "h2s", 0), h3 = ts_trace(s, "h3", 0),
        hb = ts_trace(s, "hb", 0), k = ts_trace(s, "k", 0);
    if (ts_run_ok(s)) {
      CHECK(max_err(s, h2, second_order) < 5e-10);
      CHECK(max_err(s, h2s, second_order) < 5e-10);
      CHECK(max_err(s, h3, third_order) < 3e-10);
      CHECK_NEAR(ts_at(s, h2, 1.5), second_order(1.5), 5e-10);
      /* biproper: the input goes straight through at the start, y(0) = 1 */
      CHECK_NEAR(s->v[hb][0], 1, 1e-15);
      CHECK(max_err(s, hb, biproper) < 5e-10);
      CHECK(s->v[k][0] == 3 && ts_last(s, k) == 3);
    }
    ts_free(s);
  }

  /* feedthrough: a step at t = 1 reaches a biproper output at that step, and a strictly
   * proper transfer function closes a feedback loop without an algebraic loop */
  s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' start='-1' stop='4'/>"
      "<block name='st' type='step'><param name='time' value='1'/></block>"
      "<block name='hb' type='transfer_function'><param name='num' value='[1 1]'/>"
      "  <param name='den' value='[1 2]'/></block>"
      "<block name='r' type='constant'><param name='value' value='1'/></block>"
      "<block name='e' type='sum'><param name='signs' value='+-'/></block>"
      "<block name='p' type='transfer_function'><param name='num' value='1'/>"
      "  <param name='den' value='[1 1]'/></block>"
      "<wire from='st' to='hb'/><wire from='r' to='e.u1'/><wire from='p' to='e.u2'/>"
      "<wire from='e' to='p'/></diagram>");
  if (s) {
    int hb = ts_trace(s, "hb", 0), p = ts_trace(s, "p", 0);
    if (ts_run_ok(s)) {
      CHECK(ts_at(s, hb, 0.99) == 0);
      CHECK_NEAR(ts_at(s, hb, 1), 1, 1e-15);
      CHECK_NEAR(ts_at(s, hb, 2), biproper(1), 5e-10);
      double m = 0;
      for (long k = 0; k < s->n; k++) m = tl_worst(m, fabs(s->v[p][k] - closed_loop(s->t[k] + 1)));
      CHECK(m < 5e-10);
    }
    ts_free(s);
  }
  CHECK_HAS(ts_error("<diagram format='1'>"
                     "<block name='r' type='constant'><param name='value' value='1'/></block>"
                     "<block name='e' type='sum'><param name='signs' value='+-'/></block>"
                     "<block name='p' type='transfer_function'><param name='num' value='[1 1]'/>"
                     "  <param name='den' value='[1 2]'/></block>"
                     "<wire from='r' to='e.u1'/><wire from='p' to='e.u2'/>"
                     "<wire from='e' to='p'/></diagram>"),
            "algebraic loop through 2 blocks");

  /* y0: the states start at the equilibrium with that output; fed the equilibrium input
   * (u = y0 * den(0)/num(0)) the output stays there */
  s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' stop='2'/>"
      "<block name='one' type='constant'><param name='value' value='1'/></block>"
      "<block name='h2' type='transfer_function'><param name='num' value='2'/>"
      "  <param name='den' value='[1 2 4]'/><param name='y0' value='0.5'/></block>"
      "<block name='z' type='constant'><param name='value' value='0'/></block>"
      "<block name='h1' type='transfer_function'><param name='num' value='3'/>"
      "  <param name='den' value='[1 1]'/><param name='y0' value='2'/></block>"
      "<wire from='one' to='h2'/><wire from='z' to='h1'/></diagram>");
  if (s) {
    int h2 = ts_trace(s, "h2", 0), h1 = ts_trace(s, "h1", 0);
    if (ts_run_ok(s)) {
      double m = 0;
      for (long k = 0; k < s->n; k++) m = tl_worst(m, fabs(s->v[h2][k] - 0.5));
      CHECK(m < 1e-14);
      /* from 2 with zero input: 2 exp(-t) */
      CHECK(s->v[h1][0] == 2);
      CHECK_NEAR(ts_last(s, h1), 2 * exp(-2), 1e-10);
    }
    ts_free(s);
  }

#define TF_ERR(num, den, extra)                                                        \
  ts_error("<diagram format='1'>"                                                      \
           "<block name='one' type='constant'><param name='value' value='1'/></block>" \
           "<block name='h' type='transfer_function'><param name='num' value='" num    \
           "'/><param name='den' value='" den "'/>" extra "</block>"                   \
           "<wire from='one' to='h'/></diagram>")
  CHECK_HAS(TF_ERR("[1 0 0]", "[1 1]", ""),
            "block 'h' (transfer_function): parameter 'num': improper transfer function: "
            "numerator degree 2 exceeds denominator degree 1");
  CHECK_HAS(TF_ERR("1", "[0 0]", ""), "parameter 'den': the denominator is zero");
  CHECK_HAS(TF_ERR("[1 0]", "[1 1]", "<param name='y0' value='1'/>"),
            "parameter 'y0': no equilibrium has output 1");
  CHECK_HAS(TF_ERR("1", "1", "<param name='y0' value='1'/>"), "parameter 'y0': a transfer function of order 0");
  CHECK(strcmp(TF_ERR("[1 0]", "[1 1]", "<param name='y0' value='0'/>"), "") == 0);
  /* leading zeros of num do not count towards its degree */
  CHECK(strcmp(TF_ERR("[0 0 1]", "[1 1]", ""), "") == 0);
  CHECK_HAS(ts_error("<diagram format='1'>"
                     "<block name='v' type='constant'><param name='value' value='[1 2]'/></block>"
                     "<block name='h' type='transfer_function'><param name='num' value='1'/>"
                     "<param name='den' value='[1 1]'/></block>"
                     "<wire from='v' to='h'/></diagram>"),
            "width mismatch");
}

static double lag0(double t) { return 2 * (1 - exp(-t / 0.5)); }
static double lag1(double t) { return 4 + (1 - 4) * exp(-t / 2); }

static void test_first_order_lag(void) {
  ts_sim *s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' stop='5'/>"
      "<block name='u' type='constant'><param name='value' value='[1 2]'/></block>"
      "<block name='l' type='first_order_lag'><param name='tau' value='[0.5 2]'/>"
      "  <param name='gain' value='2'/><param name='y0' value='[0 1]'/></block>"
      "<wire from='u' to='l'/></diagram>");
  if (s) {
    int l0 = ts_trace(s, "l", 0), l1 = ts_trace(s, "l", 1);
    if (ts_run_ok(s)) {
      CHECK(s->v[l0][0] == 0 && s->v[l1][0] == 1);
      CHECK(max_err(s, l0, lag0) < 2e-9);
      CHECK(max_err(s, l1, lag1) < 1e-10);
      CHECK_NEAR(ts_at(s, l0, 0.5), 2 * (1 - exp(-1)), 2e-9);
    }
    ts_free(s);
  }
  /* not fed through: closes a loop (y' = (u - 2y)/tau with u = 1: y = (1 - e^(-2t))/2) */
  s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' stop='3'/>"
      "<block name='r' type='constant'><param name='value' value='1'/></block>"
      "<block name='e' type='sum'><param name='signs' value='+-'/></block>"
      "<block name='l' type='first_order_lag'><param name='tau' value='1'/></block>"
      "<wire from='r' to='e.u1'/><wire from='l' to='e.u2'/><wire from='e' to='l'/></diagram>");
  if (s) {
    int l = ts_trace(s, "l", 0);
    if (ts_run_ok(s)) CHECK(max_err(s, l, closed_loop) < 5e-10);
    ts_free(s);
  }
  CHECK_HAS(ts_error("<diagram format='1'>"
                     "<block name='u' type='constant'><param name='value' value='1'/></block>"
                     "<block name='l' type='first_order_lag'><param name='tau' value='0'/></block>"
                     "<wire from='u' to='l'/></diagram>"),
            "block 'l' (first_order_lag): parameter 'tau': time constant must be > 0");
  CHECK_HAS(ts_error("<diagram format='1'>"
                     "<block name='u' type='constant'><param name='value' value='1'/></block>"
                     "<block name='l' type='first_order_lag'><param name='tau' value='[1 2]'/></block>"
                     "<wire from='u' to='l'/></diagram>"),
            "parameter 'tau': 2 values for an input 1 wide");
  CHECK_HAS(ts_error("<diagram format='1'>"
                     "<block name='u' type='constant'><param name='value' value='1'/></block>"
                     "<block name='l' type='first_order_lag'/>"
                     "<wire from='u' to='l'/></diagram>"),
            "missing required parameter 'tau'");
}

static void test_unit_delay(void) {
  ts_sim *s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' start='-1' stop='1'/>"
      "<block name='t' type='clock'/>"
      "<block name='d' type='unit_delay'><param name='x0' value='-7'/></block>"
      "<block name='d5' type='unit_delay'><param name='x0' value='9'/>"
      "  <param name='sample_time' value='0.05'/></block>"
      "<block name='i' type='integrator'/>"
      /* a counter: n[k] = n[k-1] + 1, a loop broken by the delay */
      "<block name='one' type='constant'><param name='value' value='1'/></block>"
      "<block name='n' type='unit_delay'/>"
      "<block name='inc' type='sum'/>"
      "<block name='v' type='constant'><param name='value' value='[1 2]'/></block>"
      "<block name='dv' type='unit_delay'><param name='x0' value='[5 6]'/></block>"
      "<wire from='t' to='d'/><wire from='t' to='d5'/><wire from='d' to='i.u'/>"
      "<wire from='n' to='inc.u1'/><wire from='one' to='inc.u2'/><wire from='inc' to='n'/>"
      "<wire from='v' to='dv'/></diagram>");
  if (s) {
    int t = ts_trace(s, "t", 0), d = ts_trace(s, "d", 0), d5 = ts_trace(s, "d5", 0),
        in = ts_trace(s, "i", 0), n = ts_trace(s, "n", 0), dv0 = ts_trace(s, "dv", 0),
        dv1 = ts_trace(s, "dv", 1);
    if (ts_run_ok(s)) {
      int ok = s->v[d][0] == -7, ok5 = 1, okn = 1;
      for (long k = 1; k < s->n; k++) ok &= s->v[d][k] == s->v[t][k - 1];
      for (long k = 0; k < s->n; k++) {
        ok5 &= s->v[d5][k] == (k < 5 ? 9 : s->v[t][(k / 5 - 1) * 5]);
        okn &= s->v[n][k] == (double)k;
      }
      CHECK(ok);
      CHECK(ok5);
      CHECK(okn);
      CHECK(s->v[d5][4] == 9 && s->v[d5][5] == -1 && s->v[d5][9] == -1);
      CHECK_NEAR(s->v[d5][10], -0.95, 1e-15);
      /* held through minor steps: the integral is h times the sum of the major outputs */
      double sum = 0;
      for (long k = 0; k + 1 < s->n; k++) sum += 0.01 * s->v[d][k];
      CHECK_NEAR(ts_last(s, in), sum, 1e-13);
      CHECK(s->v[dv0][0] == 5 && s->v[dv1][0] == 6 && s->v[dv0][1] == 1 && s->v[dv1][1] == 2);
    }
    ts_free(s);
  }
  /* a sample time that is not a multiple of the solver step is a load error */
  CHECK_HAS(ts_error("<diagram format='1'><solver step='0.01' stop='1'/><block name='t' type='clock'/>"
                     "<block name='d' type='unit_delay'><param name='sample_time' value='0.015'/></block>"
                     "<wire from='t' to='d'/></diagram>"),
            "block 'd' (unit_delay): parameter 'sample_time': 0.015 s is not a multiple of the "
            "solver step 0.01 s");
  CHECK_HAS(ts_error("<diagram format='1'><block name='t' type='clock'/>"
                     "<block name='d' type='unit_delay'><param name='sample_time' value='-1'/>"
                     "</block><wire from='t' to='d'/></diagram>"),
            "block 'd' (unit_delay): parameter 'sample_time': must be >= 0");
  CHECK_HAS(ts_error("<diagram format='1'><block name='t' type='clock'/>"
                     "<block name='d' type='unit_delay'><param name='x0' value='[1 2]'/>"
                     "</block><wire from='t' to='d'/></diagram>"),
            "parameter 'x0': 2 values for an input 1 wide");
}

static void test_memory(void) {
  ts_sim *s = ts_load_ok(
      "<diagram format='1'><solver step='0.01' start='-5' stop='0'/>"
      "<block name='t' type='clock'/>"
      "<block name='m' type='memory'><param name='x0' value='3'/></block>"
      "<block name='i' type='integrator'/>"
      /* y = 1 + memory(-y/2): a loop broken by the memory, y[k] = 1 - y[k-1]/2 */
      "<block name='one' type='constant'><param name='value' value='1'/></block>"
      "<block name='y' type='sum'><param name='signs' value='+-'/></block>"
      "<block name='h' type='gain'><param name='k' value='0.5'/></block>"
      "<block name='mm' type='memory'/>"
      "<wire from='t' to='m'/><wire from='m' to='i.u'/>"
      "<wire from='one' to='y.u1'/><wire from='mm' to='y.u2'/><wire from='y' to='h'/>"
      "<wire from='h' to='mm'/></diagram>");
  if (s) {
    int t = ts_trace(s, "t", 0), m = ts_trace(s, "m", 0), in = ts_trace(s, "i", 0),
        y = ts_trace(s, "y", 0);
    if (ts_run_ok(s)) {
      int ok = s->v[m][0] == 3, oky = 1;
      double yk = 1;
      for (long k = 1; k < s->n; k++) {
        ok &= s->v[m][k] == s->v[t][k - 1];
        yk = 1 - yk / 2;
        oky &= s->v[y][k] == yk;
      }
      CHECK(ok);
      CHECK(s->v[y][0] == 1 && oky);
      double sum = 0;
      for (long k = 0; k + 1 < s->n; k++) sum += 0.01 * s->v[m][k];
      CHECK_NEAR(ts_last(s, in), sum, 1e-12);
    }
    ts_free(s);
  }
  CHECK_HAS(ts_error("<diagram format='1'><block name='t' type='clock'/>"
                     "<block name='m' type='memory'><param name='x0' value='[1 2 3]'/>"
                     "</block><wire from='t' to='m'/></diagram>"),
            "block 'm' (memory): parameter 'x0': 3 values for an input 1 wide");
}

int main(void) {
  test_transfer_function();
  test_first_order_lag();
  test_unit_delay();
  test_memory();
  return tl_done("test_blocks_dynamic");
}
