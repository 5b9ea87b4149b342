/* test_solver.c: solver accuracy against analytic solutions, convergence order, determinism. */
#include "testlib.h"
#include "testsim.h"

/* dx/dt = -x, x(0) = 1: x(t) = exp(-t) */
static const char *decay_xml =
    "<diagram name='decay' format='1'>\n"
    "  <solver type='%s' step='%s' stop='2'/>\n"
    "  <block name='x' type='integrator'><param name='x0' value='1'/></block>\n"
    "  <block name='k' type='gain'><param name='k' value='-1'/></block>\n"
    "  <wire from='x' to='k'/>\n"
    "  <wire from='k' to='x.u'/>\n"
    "</diagram>\n";

static double decay_error(const char *solver, const char *step) {
  char xml[1024];
  snprintf(xml, sizeof xml, decay_xml, solver, step);
  ts_sim *s = ts_load(xml);
  if (!s) {
    fprintf(stderr, "%s\n", ts_last_error);
    return NAN;
  }
  int x = ts_trace(s, "x", 0);
  if (ts_run(s)) fprintf(stderr, "%s\n", s->err.msg);
  double err = 0;
  for (long k = 0; k < s->n; k++) err = tl_worst(err, fabs(s->v[x][k] - exp(-s->t[k])));
  ts_free(s);
  return err;
}

int main(void) {
  double e_rk4 = decay_error("rk4", "0.01"), e_rk4h = decay_error("rk4", "0.005");
  CHECK(e_rk4 < 1e-10);
  /* fourth order: halving the step divides the error by about 16 */
  CHECK(e_rk4 / e_rk4h > 14 && e_rk4 / e_rk4h < 18);
  double e_eu = decay_error("euler", "0.01"), e_euh = decay_error("euler", "0.005");
  CHECK(e_eu < 2e-3);
  CHECK(e_eu / e_euh > 1.9 && e_eu / e_euh < 2.1); /* first order */
  double e_v = decay_error("rkf45", "0.1");
  CHECK(e_v < 1e-6); /* variable step with default rtol 1e-6 */
  CHECK(decay_error("rk8pd", "0.1") < 1e-7);

  /* negative start time (ALPHA starts at -5 s): the clock reads it, the grid hits 0 exactly */
  ts_sim *s = ts_load(
      "<diagram format='1'><solver step='0.01' start='-5' stop='1'/>"
      "<block name='t' type='clock'/></diagram>");
  CHECK(s != NULL);
  if (s) {
    int t = ts_trace(s, "t", 0);
    CHECK(ts_run(s) == 0);
    CHECK(s->n == 601);
    CHECK_NEAR(s->v[t][0], -5, 0);
    CHECK_NEAR(s->v[t][500], 0, 1e-12);
    CHECK_NEAR(ts_last(s, t), 1, 1e-12);
    ts_free(s);
  }

  /* run times changed between runs without reloading */
  s = ts_load("<diagram format='1'><solver step='0.5' stop='1'/><block name='t' type='clock'/></diagram>");
  if (s) {
    bd_err e = {0};
    int t = ts_trace(s, "t", 0);
    CHECK(bd_model_set_times(s->m, -2, 3, &e) == 0);
    CHECK(ts_run(s) == 0 && s->n == 11);
    CHECK_NEAR(s->v[t][0], -2, 0);
    CHECK_NEAR(ts_last(s, t), 3, 0);
    CHECK(bd_model_set_times(s->m, 3, 2, &e) == -1);
    CHECK_HAS(e.msg, "bad run times");
    ts_free(s);
  }

  /* determinism: two runs give bit-identical traces */
  char xml[1024];
  snprintf(xml, sizeof xml, decay_xml, "rk4", "0.01");
  ts_sim *a = ts_load(xml), *b = ts_load(xml);
  CHECK(a && b);
  if (a && b) {
    ts_trace(a, "x", 0);
    ts_trace(b, "x", 0);
    ts_run(a);
    ts_run(b);
    ts_run(b); /* a second run of the same model starts from scratch */
    CHECK(a->n == b->n && memcmp(a->v[0], b->v[0], sizeof(double) * (size_t)a->n) == 0);
  }
  ts_free(a);
  ts_free(b);
  return tl_done("test_solver");
}
