/* fuzz_json.c: libFuzzer harness: the input as a JSON result file, read by the depth-limited
 * reader of `alphasim compare A.json B.json` (pr_json_read) and compared with itself. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "pr_json.h"

/* The input goes to one file per process (the reader takes a path). */
static const char *input_path(void) {
  static char path[4096];
  if (!path[0]) {
    const char *dir = getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/fuzz_json_%d.json", dir && *dir ? dir : "/tmp", (int)getpid());
  }
  return path;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = input_path();
  FILE *f = fopen(path, "wb");
  if (!f) abort(); /* the harness cannot work without its file */
  if (fwrite(data, 1, size, f) != size || fclose(f) != 0) abort();
  bd_err e = {0};
  pr_json *j = pr_json_read(path, &e);
  if (j) {
    bd_compare_tol *t = bd_compare_tol_new(0, 0);
    FILE *null = fopen("/dev/null", "w");
    if (t && null && pr_json_compare(null, j, j, t, 0, 1) != 0) abort(); /* itself: all pass */
    if (null) fclose(null);
    bd_compare_tol_free(t);
    pr_json_free(j);
  }
  return 0;
}
