/* tc_rows.c: read test-car-list rows (CSV with text and number columns) for alphasim tstcar;
 * a bad cell marks its row with the row number and column, a missing column fails the file. */
#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "tc.h"

#define TC_MAX_BYTES (64L * 1024 * 1024) /* a test car list is a few MB */
#define TC_MAX_COLS 256

/* The columns a row needs, in the order of the fields they fill. */
enum { C_DISP, C_HP, C_ETW, C_AXLE, C_NV, C_A, C_B, C_C, C_GEARS, C_TRANS, C_DRIVE, C_NREQ };
static const char *const req_names[C_NREQ] = {
    "displacement_L", "rated_hp",           "etw_lb",
    "axle_ratio",     "n_v_ratio",          "target_A_lbf",
    "target_B_lbf_per_mph", "target_C_lbf_per_mph2", "gears",
    "trans_type_code", "drive_code"};
/* Optional columns: the label and the measured values. */
enum { O_MAKE, O_MODEL, O_FTP, O_HWY, O_N };
static const char *const opt_names[O_N] = {"make", "model", "ftp_co2_g_per_mi", "hwy_co2_g_per_mi"};

/* Split one line in place at commas; a field in double quotes may hold commas and "" for a
 * quote. Returns the number of fields (at most max), -1 if more. */
static int split_line(char *line, char **field, int max) {
  int n = 0;
  char *p = line;
  for (;;) {
    if (n >= max) return -1;
    char *w = p;
    field[n++] = w;
    if (*p == '"') {
      p++;
      while (*p && !(*p == '"' && p[1] != '"')) {
        if (*p == '"') p++; /* "" */
        *w++ = *p++;
      }
      if (*p == '"') p++;
      while (*p && *p != ',') p++; /* text after the closing quote is dropped */
    } else {
      while (*p && *p != ',') *w++ = *p++;
    }
    const int more = *p == ',';
    *w = '\0';
    if (!more) return n;
    p++;
  }
}

static char *trim(char *s) {
  while (*s == ' ' || *s == '\t') s++;
  size_t l = strlen(s);
  while (l && (s[l - 1] == ' ' || s[l - 1] == '\t' || s[l - 1] == '\r')) s[--l] = '\0';
  return s;
}

/* A number cell; 0 with *v set, else the reason. */
static const char *number(const char *s, double *v) {
  if (!*s) return "empty";
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  if (end == s || *end) return "not a number";
  if (!isfinite(*v)) return "not finite";
  return NULL;
}

static char *read_file(const char *path, bd_err *e) {
  struct stat st;
  if (stat(path, &st) != 0)
    return bd_err_set(e, path, 0, "cannot open: %s", strerror(errno)), NULL;
  if (!S_ISREG(st.st_mode)) return bd_err_set(e, path, 0, "not a regular file"), NULL;
  if (st.st_size > TC_MAX_BYTES)
    return bd_err_set(e, path, 0, "too large (%lld bytes; limit %ld)", (long long)st.st_size,
                      TC_MAX_BYTES), NULL;
  FILE *f = fopen(path, "rb");
  if (!f) return bd_err_set(e, path, 0, "cannot open: %s", strerror(errno)), NULL;
  char *buf = malloc((size_t)st.st_size + 1);
  if (!buf) {
    fclose(f);
    return bd_err_set(e, path, 0, "out of memory"), NULL;
  }
  size_t got = fread(buf, 1, (size_t)st.st_size, f);
  fclose(f);
  buf[got] = '\0';
  if (memchr(buf, '\0', got)) {
    free(buf);
    return bd_err_set(e, path, 0, "binary data (NUL byte) in a CSV file"), NULL;
  }
  return buf;
}

/* Fill row r from its fields; a bad cell sets r->err. */
static void fill_row(const char *path, tc_row *r, char **fld, int nf, const int *req) {
  double v[C_GEARS + 1];
  for (int c = 0; c < C_NREQ; c++) {
    const char *s = req[c] < nf ? trim(fld[req[c]]) : "";
    if (c == C_TRANS || c == C_DRIVE) {
      if (!*s || strlen(s) >= TC_TEXT) {
        snprintf(r->err, TC_MSG, "%s:%d: row %d: column '%s': %s", path, r->line, r->row,
                 req_names[c], *s ? "too long" : "empty");
        return;
      }
      strcpy(c == C_TRANS ? r->trans : r->drive, s);
      continue;
    }
    const char *why = number(s, &v[c]);
    if (why) {
      snprintf(r->err, TC_MSG, "%s:%d: row %d: column '%s': %s '%s'", path, r->line, r->row,
               req_names[c], why, BD_QUOTE(s));
      return;
    }
  }
  r->disp_L = v[C_DISP];
  r->rated_hp = v[C_HP];
  r->etw_lb = v[C_ETW];
  r->axle = v[C_AXLE];
  r->nv = v[C_NV];
  r->A_lbf = v[C_A];
  r->B_lbf_mph = v[C_B];
  r->C_lbf_mph2 = v[C_C];
  if (v[C_GEARS] != floor(v[C_GEARS]) || v[C_GEARS] < 1 || v[C_GEARS] > 99) {
    snprintf(r->err, TC_MSG, "%s:%d: row %d: column 'gears': %g is not a gear count 1 to 99",
             path, r->line, r->row, v[C_GEARS]);
    return;
  }
  r->gears = (int)v[C_GEARS];
  static const struct { int col; const char *what; double lo, hi; } range[] = {
      {C_DISP, "displacement_L", 0.5, 10}, {C_HP, "rated_hp", 30, 2000},
      {C_ETW, "etw_lb", 1000, 20000},      {C_AXLE, "axle_ratio", 0, 10}, /* 0: unknown */
      {C_NV, "n_v_ratio", 5, 100},
  };
  for (size_t i = 0; i < sizeof range / sizeof range[0]; i++) {
    const double x = v[range[i].col];
    if (range[i].col == C_NV && x == 0) continue; /* unknown: the rules' default */
    if (!(x >= range[i].lo && x <= range[i].hi)) {
      snprintf(r->err, TC_MSG, "%s:%d: row %d: column '%s': %g is outside %g to %g", path,
               r->line, r->row, range[i].what, x, range[i].lo, range[i].hi);
      return;
    }
  }
}

int tc_rows_read(const char *path, tc_rows *rows, bd_err *e) {
  assert(path && rows);
  memset(rows, 0, sizeof *rows);
  char *buf = read_file(path, e);
  if (!buf) return -1;
  char **fld = malloc(sizeof(char *) * TC_MAX_COLS);
  int req[C_NREQ], opt[O_N], have_header = 0, lineno = 0, cap = 0, nhead = 0;
  if (!fld) goto oom;
  char *p = buf;
  if ((unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB && (unsigned char)p[2] == 0xBF)
    p += 3;
  while (*p) {
    char *eol = strchr(p, '\n'), *next = eol ? eol + 1 : p + strlen(p);
    if (eol) *eol = '\0';
    lineno++;
    char *line = trim(p);
    p = next;
    if (!*line || *line == '#') continue;
    const int nf = split_line(line, fld, TC_MAX_COLS);
    if (nf < 0) {
      bd_err_set(e, path, lineno, "more than %d columns", TC_MAX_COLS);
      goto fail;
    }
    if (!have_header) {
      have_header = 1;
      nhead = nf;
      for (int c = 0; c < C_NREQ; c++) req[c] = -1;
      for (int c = 0; c < O_N; c++) opt[c] = -1;
      for (int i = nf - 1; i >= 0; i--) {
        const char *h = trim(fld[i]);
        for (int c = 0; c < C_NREQ; c++)
          if (!strcmp(h, req_names[c])) req[c] = i;
        for (int c = 0; c < O_N; c++)
          if (!strcmp(h, opt_names[c])) opt[c] = i;
      }
      for (int c = 0; c < C_NREQ; c++)
        if (req[c] < 0) {
          bd_err_set(e, path, lineno, "the header has no column '%s' (alphasim tstcar needs "
                     "the test car list's columns; see doc/tstcar.md)", req_names[c]);
          goto fail;
        }
      continue;
    }
    if (rows->n >= cap) {
      const int nc = cap ? 2 * cap : 256;
      tc_row *nr = realloc(rows->r, sizeof(tc_row) * (size_t)nc);
      if (!nr) goto oom;
      rows->r = nr;
      cap = nc;
    }
    tc_row *r = &rows->r[rows->n];
    memset(r, 0, sizeof *r);
    r->row = ++rows->n;
    r->line = lineno;
    r->ftp_meas = r->hwy_meas = NAN;
    if (nf != nhead) {
      snprintf(r->err, TC_MSG, "%s:%d: row %d: %d fields, the header has %d columns", path,
               lineno, r->row, nf, nhead);
      continue;
    }
    snprintf(r->model, TC_LABEL, "%s", opt[O_MODEL] >= 0 ? trim(fld[opt[O_MODEL]]) : "");
    snprintf(r->label, TC_LABEL, "%.40s %.50s", opt[O_MAKE] >= 0 ? trim(fld[opt[O_MAKE]]) : "",
             r->model);
    if (opt[O_FTP] >= 0 && number(trim(fld[opt[O_FTP]]), &r->ftp_meas)) r->ftp_meas = NAN;
    if (opt[O_HWY] >= 0 && number(trim(fld[opt[O_HWY]]), &r->hwy_meas)) r->hwy_meas = NAN;
    fill_row(path, r, fld, nf, req);
  }
  if (!have_header) {
    bd_err_set(e, path, 0, "empty file (no header)");
    goto fail;
  }
  if (rows->n == 0) {
    bd_err_set(e, path, lineno, "a header but no data rows");
    goto fail;
  }
  rows->has_measured = opt[O_FTP] >= 0 && opt[O_HWY] >= 0;
  free(fld);
  free(buf);
  return 0;
oom:
  bd_err_set(e, path, 0, "out of memory");
fail:
  free(fld);
  free(buf);
  tc_rows_free(rows);
  return -1;
}

void tc_rows_free(tc_rows *rows) {
  if (!rows) return;
  free(rows->r);
  rows->r = NULL;
  rows->n = 0;
}
