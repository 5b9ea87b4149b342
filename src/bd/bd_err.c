/* bd_err.c: formatting of runtime error reports. */
#include "bd_err.h"

#include <assert.h>
#include <stdio.h>
#include <string.h>

int bd_err_setv(bd_err *e, const char *file, int line, const char *fmt, va_list ap) {
  if (!e || e->set) return -1;
  size_t n = 0;
  if (file && line > 0)
    n = (size_t)snprintf(e->msg, sizeof e->msg, "%s:%d: ", file, line);
  else if (file)
    n = (size_t)snprintf(e->msg, sizeof e->msg, "%s: ", file);
  if (n >= sizeof e->msg) n = sizeof e->msg - 1;
  vsnprintf(e->msg + n, sizeof e->msg - n, fmt, ap);
  /* One line only: replace embedded newlines (e.g. from libxml2 messages). */
  for (char *p = e->msg; *p; p++)
    if (*p == '\n' || *p == '\r') *p = ' ';
  size_t len = strlen(e->msg);
  while (len > 0 && e->msg[len - 1] == ' ') e->msg[--len] = '\0';
  e->set = 1;
  return -1;
}

int bd_err_set(bd_err *e, const char *file, int line, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  bd_err_setv(e, file, line, fmt, ap);
  va_end(ap);
  return -1;
}

void bd_err_clear(bd_err *e) {
  if (!e) return;
  e->set = 0;
  e->msg[0] = '\0';
}

const char *bd_err_quote(char *buf, const char *s) {
  assert(buf);
  if (!s) s = "";
  size_t n = strnlen(s, BD_ERR_QUOTE + 1), cut = n > BD_ERR_QUOTE;
  if (cut) {
    n = BD_ERR_QUOTE;
    while (n > 0 && ((unsigned char)s[n] & 0xC0) == 0x80) n--; /* not inside a character */
  }
  for (size_t i = 0; i < n; i++) {
    const unsigned char ch = (unsigned char)s[i];
    buf[i] = ch < 0x20 || ch == 0x7f ? '?' : (char)ch;
  }
  if (cut) {
    memcpy(buf + n, "...", 3);
    n += 3;
  }
  buf[n] = '\0';
  return buf;
}
