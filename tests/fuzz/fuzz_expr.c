/* fuzz_expr.c: libFuzzer harness: the input as a parameter expression (bd_expr_eval), with the
 * names a (scalar), v (3-vector) and M (2 x 2 matrix) defined. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bd_expr.h"

static int resolve(void *ctx, const char *name, bd_vec *out, char *msg, size_t n) {
  (void)ctx;
  static const double a[] = {2.5}, v[] = {1, -2, 3}, M[] = {1, 2, 3, 4};
  const double *src = NULL;
  int len = 0, rows = 1;
  if (!strcmp(name, "a")) {
    src = a;
    len = 1;
  } else if (!strcmp(name, "v")) {
    src = v;
    len = 3;
  } else if (!strcmp(name, "M")) {
    src = M;
    len = 4;
    rows = 2;
  } else {
    snprintf(msg, n, "unknown name '%s'", name);
    return -1;
  }
  out->v = malloc(sizeof(double) * (size_t)len);
  if (!out->v) {
    snprintf(msg, n, "out of memory");
    return -1;
  }
  memcpy(out->v, src, sizeof(double) * (size_t)len);
  out->n = len;
  out->rows = rows;
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1); /* the evaluator reads a C string */
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  bd_vec out = {0};
  char msg[256];
  if (bd_expr_eval(text, resolve, NULL, &out, msg, sizeof msg) == 0) bd_vec_free(&out);
  free(text);
  return 0;
}
