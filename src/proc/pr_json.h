/* pr_json.h: the numbers of a JSON document as (path, value) leaves, and a comparison of two
 * such documents (results kept against results now: `alphasim compare A.json B.json`). */
#ifndef PR_JSON_H
#define PR_JSON_H

#include <stdio.h>

#include "bd_compare.h"
#include "bd_err.h"

/* Writing JSON: s as a string (quotes, backslashes and control characters escaped; NULL as
 * ""), v as a number with 10 significant digits (null when not finite). */
void pr_json_str(FILE *f, const char *s);
void pr_json_num(FILE *f, double v);

/* Nesting a document may have at most (the reader recurses once per level). */
#define PR_JSON_MAX_DEPTH 64

/* One number (or null) of a document, by its path: keys joined by '.', array elements as
 * [i] ("tests.ftp.phases[1].co2_g_per_mi"). Strings and booleans are not leaves. */
typedef struct pr_json_leaf {
  char *path;
  double v;       /* NAN for null */
  int null;       /* 1: the value was null */
} pr_json_leaf;

typedef struct pr_json {
  char *file;
  pr_json_leaf *leaf;  /* in document order */
  int n, cap;
} pr_json;

/* Read path's numeric leaves; NULL with e naming the file, line and column of a syntax error
 * (or a document nested deeper than PR_JSON_MAX_DEPTH). */
pr_json *pr_json_read(const char *path, bd_err *e);
void pr_json_free(pr_json *j);

/* The comparison of every leaf of ref with the same path in res: a number passes within
 * abstol + reltol |ref| (the last rule of tol whose glob matches the path, else its defaults),
 * null matches null only; a leaf missing from res fails. Prints one line per leaf compared
 * (only failures when quiet) and a summary to f (with the count of res's leaves ref lacks when
 * count_extra); returns the number of failures. */
int pr_json_compare(FILE *f, const pr_json *res, const pr_json *ref, const bd_compare_tol *tol,
                    int quiet, int count_extra);

#endif
