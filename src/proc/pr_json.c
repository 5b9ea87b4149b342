/* pr_json.c: a small, depth-limited JSON reader keeping a document's numbers as path/value
 * leaves, and the leaf-by-leaf comparison of two documents within tolerances. */
#include "pr_json.h"

#include <assert.h>
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PATH_MAX_LEN 512 /* a leaf's path, bytes (longer keys are cut) */

typedef struct rd {
  const char *s, *p, *file;
  pr_json *j;
  bd_err *e;
} rd;

/* The line and column (1-based) of p. */
static void where(const rd *r, const char *p, int *line, int *col) {
  *line = 1;
  *col = 1;
  for (const char *c = r->s; c < p; c++) {
    if (*c == '\n') ++*line, *col = 1;
    else ++*col;
  }
}

static int fail(rd *r, const char *what) {
  int line, col;
  where(r, r->p, &line, &col);
  char near[BD_ERR_QUOTE_BUF];
  char piece[BD_ERR_QUOTE + 1];
  size_t n = strcspn(r->p, "\n");
  if (n > BD_ERR_QUOTE) n = BD_ERR_QUOTE;
  memcpy(piece, r->p, n);
  piece[n] = '\0';
  return bd_err_set(r->e, r->file, line, "column %d: %s%s%s%s", col, what, *r->p ? " at '" : "",
                    *r->p ? bd_err_quote(near, piece) : " at the end", *r->p ? "'" : "");
}

static void ws(rd *r) {
  while (*r->p == ' ' || *r->p == '\t' || *r->p == '\n' || *r->p == '\r') r->p++;
}

static int add_leaf(rd *r, const char *path, double v, int null) {
  pr_json *j = r->j;
  if (j->n >= j->cap) {
    const int nc = j->cap ? 2 * j->cap : 64;
    pr_json_leaf *nl = realloc(j->leaf, sizeof *nl * (size_t)nc);
    if (!nl) return bd_err_set(r->e, r->file, 0, "out of memory");
    j->leaf = nl;
    j->cap = nc;
  }
  if (!(j->leaf[j->n].path = strdup(path))) return bd_err_set(r->e, r->file, 0, "out of memory");
  j->leaf[j->n].v = v;
  j->leaf[j->n].null = null;
  j->n++;
  return 0;
}

/* A string (at its opening quote) into out (cut to n - 1 bytes; NULL: skipped). */
static int string(rd *r, char *out, size_t n) {
  assert(*r->p == '"');
  r->p++;
  size_t k = 0;
  while (*r->p != '"') {
    if (!*r->p || (unsigned char)*r->p < 0x20) return fail(r, "unterminated string");
    char c = *r->p++;
    if (c == '\\') {
      const char x = *r->p++;
      if (x == 'u') {
        for (int i = 0; i < 4; i++, r->p++)
          if (!isxdigit((unsigned char)*r->p)) return fail(r, "bad \\u escape");
        c = '?'; /* kept only for paths: any non-ASCII key character reads as '?' */
      } else if (strchr("\"\\/bfnrt", x) && x) {
        c = x == 'n' ? '\n' : x == 't' ? '\t' : x == 'b' ? '\b' : x == 'f' ? '\f' : x == 'r' ? '\r' : x;
      } else {
        r->p--;
        return fail(r, "bad escape");
      }
    }
    if (out && k + 1 < n) out[k++] = c;
  }
  r->p++;
  if (out) out[k] = '\0';
  return 0;
}

static int value(rd *r, char *path, size_t len, int depth);

static int literal(rd *r, const char *word) {
  const size_t n = strlen(word);
  if (strncmp(r->p, word, n)) return fail(r, "expected a value");
  r->p += n;
  return 0;
}

/* The value at r->p, path[0..len) its path (the buffer holds PATH_MAX_LEN bytes). */
static int value(rd *r, char *path, size_t len, int depth) {
  if (depth > PR_JSON_MAX_DEPTH) return fail(r, "nested deeper than 64 levels");
  ws(r);
  const char c = *r->p;
  if (c == '{' || c == '[') {
    const int obj = c == '{';
    r->p++;
    ws(r);
    if (*r->p == (obj ? '}' : ']')) {
      r->p++;
      return 0;
    }
    for (int i = 0;; i++) {
      size_t l = len;
      if (obj) {
        ws(r);
        if (*r->p != '"') return fail(r, "expected a key");
        char key[PATH_MAX_LEN];
        if (string(r, key, sizeof key)) return -1;
        ws(r);
        if (*r->p != ':') return fail(r, "expected ':'");
        r->p++;
        l += (size_t)snprintf(path + len, PATH_MAX_LEN - len, "%s%s", len ? "." : "", key);
      } else {
        l += (size_t)snprintf(path + len, PATH_MAX_LEN - len, "[%d]", i);
      }
      if (l >= PATH_MAX_LEN) l = PATH_MAX_LEN - 1;
      if (value(r, path, l, depth + 1)) return -1;
      path[len] = '\0';
      ws(r);
      if (*r->p == ',') {
        r->p++;
        continue;
      }
      if (*r->p == (obj ? '}' : ']')) {
        r->p++;
        return 0;
      }
      return fail(r, obj ? "expected ',' or '}'" : "expected ',' or ']'");
    }
  }
  if (c == '"') return string(r, NULL, 0);
  if (c == 't') return literal(r, "true");
  if (c == 'f') return literal(r, "false");
  if (c == 'n') {
    if (literal(r, "null")) return -1;
    return add_leaf(r, path, NAN, 1);
  }
  if (c == '-' || isdigit((unsigned char)c)) {
    char *end;
    const double v = strtod(r->p, &end);
    if (end == r->p || !isfinite(v)) return fail(r, "bad number");
    r->p = end;
    return add_leaf(r, path, v, 0);
  }
  return fail(r, "expected a value");
}

pr_json *pr_json_read(const char *path, bd_err *e) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    bd_err_set(e, path, 0, "cannot open the JSON file");
    return NULL;
  }
  size_t cap = 65536, n = 0;
  char *s = malloc(cap);
  pr_json *j = calloc(1, sizeof *j);
  if (!s || !j) goto oom;
  for (size_t k; (k = fread(s + n, 1, cap - n - 1, f)) > 0;) {
    n += k;
    if (n + 1 >= cap) {
      char *ns = realloc(s, cap * 2);
      if (!ns) goto oom;
      s = ns;
      cap *= 2;
    }
  }
  s[n] = '\0';
  if (ferror(f)) {
    bd_err_set(e, path, 0, "cannot read the JSON file");
    goto bad;
  }
  if (memchr(s, '\0', n)) {
    bd_err_set(e, path, 0, "not a JSON file (a NUL byte)");
    goto bad;
  }
  if (!(j->file = strdup(path))) goto oom;
  rd r = {s, s, path, j, e};
  char buf[PATH_MAX_LEN] = "";
  if (value(&r, buf, 0, 0)) goto bad;
  ws(&r);
  if (*r.p) {
    fail(&r, "text after the document");
    goto bad;
  }
  fclose(f);
  free(s);
  return j;
oom:
  bd_err_set(e, path, 0, "out of memory");
bad:
  fclose(f);
  free(s);
  pr_json_free(j);
  return NULL;
}

void pr_json_free(pr_json *j) {
  if (!j) return;
  for (int i = 0; i < j->n; i++) free(j->leaf[i].path);
  free(j->leaf);
  free(j->file);
  free(j);
}

void pr_json_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) {
    const unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20)
      fprintf(f, "\\u%04x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

void pr_json_num(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "%.10g", v);
  else
    fputs("null", f);
}

static const pr_json_leaf *find(const pr_json *j, const char *path, int hint) {
  if (hint >= 0 && hint < j->n && !strcmp(j->leaf[hint].path, path)) return &j->leaf[hint];
  for (int i = 0; i < j->n; i++)
    if (!strcmp(j->leaf[i].path, path)) return &j->leaf[i];
  return NULL;
}

int pr_json_compare(FILE *f, const pr_json *res, const pr_json *ref, const bd_compare_tol *tol,
                    int quiet, int count_extra) {
  int nfail = 0;
  for (int i = 0; i < ref->n; i++) {
    const pr_json_leaf *b = &ref->leaf[i], *a = find(res, b->path, i);
    const bd_compare_rule *rule = bd_compare_tol_find(tol, b->path);
    const double at = rule ? rule->abstol : tol->abstol, rt = rule ? rule->reltol : tol->reltol;
    const char *verdict;
    double dev = 0;
    if (!a) {
      verdict = "MISSING";
    } else if (b->null || a->null) {
      verdict = b->null == a->null ? "pass" : "FAIL";
    } else {
      dev = fabs(a->v - b->v);
      verdict = dev <= at + rt * fabs(b->v) ? "pass" : "FAIL";
    }
    const int bad = strcmp(verdict, "pass") != 0;
    nfail += bad;
    if (quiet && !bad) continue;
    if (!a)
      fprintf(f, "%-7s %s (reference %.10g)\n", verdict, b->path, b->v);
    else if (b->null || a->null)
      fprintf(f, "%-7s %s: %s against %s\n", verdict, b->path, a->null ? "null" : "a number",
              b->null ? "null" : "a number");
    else
      fprintf(f, "%-7s %s: %.10g against %.10g (deviation %.3g, tolerance %.3g)\n", verdict,
              b->path, a->v, b->v, dev, at + rt * fabs(b->v));
  }
  int extra = 0;
  for (int i = 0; count_extra && i < res->n; i++) extra += find(ref, res->leaf[i].path, i) == NULL;
  fprintf(f, "%s: %d of %d values within tolerance of %s", nfail ? "FAIL" : "PASS",
          ref->n - nfail, ref->n, ref->file);
  if (extra) fprintf(f, "; %d values only in %s, not compared", extra, res->file);
  fputc('\n', f);
  return nfail;
}
