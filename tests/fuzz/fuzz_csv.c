/* fuzz_csv.c: libFuzzer harness: the input as a data file, read by the CSV reader (bd_csv_read
 * and its column checks), the lookup-table loader (bk_table_from_csv) and the engine data file
 * reader (bk_engine_map_read). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bd_csv.h"
#include "core/table.h"
#include "powertrain/engine_map.h"

/* The input goes to one file per process (the readers take a path). */
static const char *input_path(void) {
  static char path[4096];
  if (!path[0]) {
    const char *dir = getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/fuzz_csv_%d.csv", dir && *dir ? dir : "/tmp", (int)getpid());
  }
  return path;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = input_path();
  FILE *f = fopen(path, "wb");
  if (!f) abort(); /* the harness cannot work without its file */
  if (fwrite(data, 1, size, f) != size || fclose(f) != 0) abort();
  bd_err e = {0};
  bd_csv *c = bd_csv_read(path, &e);
  if (c) {
    char cols[BD_CSV_LIST_MAX + 8];
    bd_csv_columns_str(c, cols, sizeof cols);
    int numeric = 1;
    for (int i = 0; i < c->ncols; i++) {
      bd_err_clear(&e);
      numeric &= bd_csv_column(c, c->header[i], &e) >= 0;
      bd_err_clear(&e);
      bd_csv_check_increasing(c, i, &e);
    }
    if (numeric && c->ncols >= 2 && c->ncols <= BK_TABLE_MAXDIM + 1) {
      int col[BK_TABLE_MAXDIM + 1];
      for (int i = 0; i < c->ncols; i++) col[i] = i;
      bd_err_clear(&e);
      bk_table_free(bk_table_from_csv(c, col, c->ncols - 1, &e));
    }
    bd_csv_free(c);
  }
  for (unsigned flags = 0; flags <= (BK_MAP_ENVELOPE | BK_MAP_CT_OPTIONAL); flags++) {
    bd_err_clear(&e);
    bk_engine_map_free(bk_engine_map_read(path, flags, 0, &e));
  }
  return 0;
}
