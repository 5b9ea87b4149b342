/* test_expr.c: parameter expressions: arithmetic, precedence, vectors, units, names, errors. */
#include "bd_expr.h"
#include "testlib.h"

static int lookup(void *ctx, const char *name, bd_vec *out, char *msg, size_t n) {
  (void)ctx;
  if (!strcmp(name, "etw")) {
    out->v = malloc(sizeof(double));
    out->v[0] = 1644.3;
    out->n = 1;
    out->rows = 1;
    return 0;
  }
  if (!strcmp(name, "bp")) {
    out->v = malloc(3 * sizeof(double));
    out->v[0] = 1, out->v[1] = 2, out->v[2] = 4;
    out->n = 3;
    out->rows = 1;
    return 0;
  }
  snprintf(msg, n, "unknown parameter '%s'", name);
  return -1;
}

/* A resolver whose name 'again' is defined through itself, one level deeper each time (as a
 * parameter defined through parameters): only the total depth limit ends the recursion. */
static int lookup_at(void *ctx, const char *name, int depth, bd_vec *out, char *msg, size_t n) {
  int *calls = ctx;
  ++*calls;
  if (strcmp(name, "again")) {
    snprintf(msg, n, "unknown parameter '%s'", name);
    return -1;
  }
  if (bd_expr_eval_at("(1 + again)", depth + 1, lookup_at, ctx, out, msg, n) == 0) return 0;
  return -1;
}

static double ev(const char *s) {
  bd_vec v;
  char msg[256];
  if (bd_expr_eval(s, lookup, NULL, &v, msg, sizeof msg)) return NAN;
  double r = v.n == 1 ? v.v[0] : NAN;
  bd_vec_free(&v);
  return r;
}

static int evv(const char *s, double *out, int max) {
  bd_vec v;
  char msg[256];
  if (bd_expr_eval(s, lookup, NULL, &v, msg, sizeof msg)) return -1;
  int n = v.n;
  for (int i = 0; i < n && i < max; i++) out[i] = v.v[i];
  bd_vec_free(&v);
  return n;
}

static const char *err(const char *s) {
  static char msg[512];
  bd_vec v;
  if (bd_expr_eval(s, lookup, NULL, &v, msg, sizeof msg) == 0) {
    bd_vec_free(&v);
    return "";
  }
  return msg;
}

int main(void) {
  CHECK_NEAR(ev("1+2*3"), 7, 0);
  CHECK_NEAR(ev("(1+2)*3"), 9, 0);
  CHECK_NEAR(ev("2^3^2"), 512, 0);  /* right-associative */
  CHECK_NEAR(ev("-2^2"), -4, 0);    /* power binds tighter than unary minus */
  CHECK_NEAR(ev("10/4"), 2.5, 0);
  CHECK_NEAR(ev("1.5e3"), 1500, 0);
  CHECK_NEAR(ev("1.015*etw"), 1.015 * 1644.3, 1e-9);
  CHECK_NEAR(ev("3625[lb]"), 3625 * 0.45359237, 1e-9);
  CHECK_NEAR(ev("60[mph] / 2"), 13.4112, 1e-12);
  CHECK_NEAR(ev("sqrt(16) + abs(-2) + max(1, 5) + min(bp)"), 4 + 2 + 5 + 1, 0);
  CHECK_NEAR(ev("pi"), M_PI, 0);
  CHECK_NEAR(ev("sum(bp)"), 7, 0);
  CHECK_NEAR(ev("numel(bp)"), 3, 0);
  CHECK_NEAR(ev("atan2(1, 1)"), M_PI / 4, 1e-15);
  double v[8];
  CHECK(evv("[1 2 3]", v, 8) == 3 && v[0] == 1 && v[1] == 2 && v[2] == 3);
  CHECK(evv("[1 -2]", v, 8) == 2 && v[0] == 1 && v[1] == -2);
  CHECK(evv("[1 - 2]", v, 8) == 1 && v[0] == -1);
  CHECK(evv("[1, 2; 3, 4]", v, 8) == 4 && v[3] == 4);
  CHECK(evv("2*bp", v, 8) == 3 && v[2] == 8);
  CHECK(evv("[0 bp 8]", v, 8) == 5 && v[4] == 8 && v[1] == 1);
  CHECK(evv("linspace(0, 1, 5)", v, 8) == 5 && v[1] == 0.25 && v[4] == 1);
  CHECK(evv("[10 20][mph]", v, 8) == -1); /* units go on numbers */
  CHECK(evv("[10[mph] 20[mph]]", v, 8) == 2 && fabs(v[1] - 8.9408) < 1e-12);
  CHECK(evv("[]", v, 8) == 0);
  CHECK(evv("+[70-[]]", v, 8) == 0); /* an empty operand inside brackets (a fuzz finding:
                                        memcpy from NULL under UBSan) */
  CHECK(evv("[1 [] 2]", v, 8) == 2 && v[1] == 2);
  CHECK_NEAR(ev("bp(3)"), 4, 0);                  /* 1-based indexing of a parameter */
  CHECK(evv("[bp(1) bp]", v, 8) == 4 && v[0] == 1 && v[3] == 4);
  CHECK(evv("bp([3 1])", v, 8) == 2 && v[0] == 4 && v[1] == 1);
  CHECK_HAS(err("bp(4)"), "index 4 of 'bp' is out of range 1..3");
  CHECK_HAS(err("bp(1.5)"), "out of range");
  CHECK_HAS(err("1 +"), "unexpected end");
  CHECK_HAS(err("(1"), "expected ')'");
  CHECK_HAS(err("foo + 1"), "unknown parameter 'foo'");
  CHECK_HAS(err("bogus(1)"), "unknown function 'bogus'");
  CHECK_HAS(err("[1 2] + [1 2 3]"), "lengths 2 and 3");
  CHECK_HAS(err("[1 2; 3]"), "different lengths");
  CHECK_HAS(err("3[furlong]"), "unknown unit");
  CHECK_HAS(err("1 2"), "unexpected '2'");
  CHECK_HAS(err("1.015*etw)"), "column 10");
  /* deep nesting is bounded, not a stack overflow */
  char deep[400];
  memset(deep, '(', 300);
  deep[300] = '1';
  deep[301] = '\0';
  CHECK_HAS(err(deep), "nested too deeply");
  /* so is a right-associative chain of '^' (150,000 of them overflowed the stack) */
  size_t npow = 150000;
  char *chain = malloc(2 * npow + 2);
  if (chain) {
    for (size_t i = 0; i < npow; i++) memcpy(chain + 2 * i, "1^", 2);
    memcpy(chain + 2 * npow, "1", 2);
    CHECK_HAS(err(chain), "nested too deeply");
    chain[2 * 60 + 1] = '\0'; /* a short chain still evaluates: 1^1^...^1 */
    CHECK_NEAR(ev(chain), 1, 0);
    free(chain);
  }
  CHECK_HAS(err("1[((((((((((((((((((((((((((((((((((m))))))))))))))))))))))))))))))))))]"),
            "unit nested too deeply");
  {
    int calls = 0;
    bd_vec r;
    char msg[512];
    CHECK(bd_expr_eval_at("again", 0, lookup_at, &calls, &r, msg, sizeof msg) == -1);
    CHECK_HAS(msg, "more than 1024 levels");
    CHECK(calls > 300 && calls <= BD_EXPR_MAX_TOTAL_DEPTH / 3 + 1); /* 3 levels per call */
    CHECK(bd_expr_eval_at("1", BD_EXPR_MAX_TOTAL_DEPTH, lookup_at, &calls, &r, msg, sizeof msg) == -1);
    CHECK(bd_expr_eval_at("2*3", BD_EXPR_MAX_TOTAL_DEPTH - 2, lookup_at, &calls, &r, msg, sizeof msg) == 0 &&
          r.n == 1 && r.v[0] == 6);
    bd_vec_free(&r);
  }
  return tl_done("test_expr");
}
