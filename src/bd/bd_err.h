/* bd_err.h: error reports of the block-diagram runtime ("FILE:LINE: what is wrong"). */
#ifndef BD_ERR_H
#define BD_ERR_H

#include <stdarg.h>

#define BD_ERR_MAX 2048

/* One error report. Functions that can fail take a bd_err* and return -1 (or NULL). */
typedef struct bd_err {
  int set;             /* nonzero once an error was recorded */
  char msg[BD_ERR_MAX]; /* "FILE:LINE: message" (or "FILE: message" when line is 0) */
} bd_err;

/* Record an error at file:line (file may be NULL, line 0 for none). Keeps the first error;
 * later calls are ignored so the root cause is what gets reported. Always returns -1. */
int bd_err_set(bd_err *e, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
int bd_err_setv(bd_err *e, const char *file, int line, const char *fmt, va_list ap);
void bd_err_clear(bd_err *e);

/* Quoting file content in a message: a bad cell, a header, an element name. A message never
 * quotes more than BD_ERR_QUOTE bytes of one such piece, so an input pointing a data parameter
 * at a private file does not print its lines. */
#define BD_ERR_QUOTE 40                     /* bytes of the piece kept */
#define BD_ERR_QUOTE_BUF (BD_ERR_QUOTE + 4) /* with "..." and the NUL */

/* s (NULL reads "") into buf (BD_ERR_QUOTE_BUF bytes): cut to at most BD_ERR_QUOTE bytes at a
 * UTF-8 character boundary, "..." appended when cut, control characters as '?'. Returns buf. */
const char *bd_err_quote(char *buf, const char *s);
/* bd_err_quote into a temporary buffer that lives until the end of the enclosing block, for a
 * printf argument: bd_err_set(e, f, l, "bad cell '%s'", BD_QUOTE(cell)). */
#define BD_QUOTE(s) bd_err_quote((char[BD_ERR_QUOTE_BUF]){0}, (s))

#endif
