/* bd_log.c: streaming CSV log writer (time[s] first, units in every header, atomic rename). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bd_model.h"

struct bd_logw {
  FILE *f;
  char *tmp;      /* temporary file, renamed to final on success */
  char *final;
  bd_model *m;
  char *buf;      /* stdio buffer */
  long long bytes; /* written so far (header and rows) */
  long long max;   /* the size budget, bytes */
};

static long long put_name(FILE *f, const char *s) {
  long long n = 0;
  for (; *s; s++, n++) fputc(*s == ',' || *s == '"' || *s == '\n' ? '_' : *s, f);
  return n;
}

bd_logw *bd_log_open(bd_model *m, bd_err *e) {
  bd_logw *w = calloc(1, sizeof *w);
  if (!w) {
    bd_err_set(e, m->output, 0, "out of memory");
    return NULL;
  }
  w->m = m;
  w->max = m->opts.max_log_bytes > 0 ? m->opts.max_log_bytes : BD_MAX_LOG_BYTES;
  w->final = strdup(m->output);
  if (asprintf(&w->tmp, "%s.tmp.XXXXXX", m->output) < 0) w->tmp = NULL;
  if (!w->final || !w->tmp) goto oom;
  int fd = mkstemp(w->tmp);
  if (fd < 0) {
    bd_err_set(e, m->output, 0, "cannot write the log: %s", strerror(errno));
    free(w->tmp);
    w->tmp = NULL;
    goto fail;
  }
  mode_t um = umask(0); /* mkstemp makes 0600 files; give the log the usual permissions */
  umask(um);
  if (fchmod(fd, 0666 & ~um) != 0) { /* not fatal */
  }
  w->f = fdopen(fd, "w");
  if (!w->f) {
    close(fd);
    goto oom;
  }
  w->buf = malloc(1 << 20);
  if (w->buf) setvbuf(w->f, w->buf, _IOFBF, 1 << 20);
  fputs("time[s]", w->f);
  w->bytes = 7;
  for (int i = 0; i < m->nlogs; i++) {
    const bd_logsig *L = &m->logs[i];
    for (int k = 0; k < L->width; k++) {
      fputc(',', w->f);
      w->bytes += 3 + put_name(w->f, L->name);
      if (L->width > 1) w->bytes += fprintf(w->f, "(%d)", k + 1);
      fputc('[', w->f);
      w->bytes += put_name(w->f, L->unit_name);
      fputc(']', w->f);
    }
  }
  fputc('\n', w->f);
  w->bytes++;
  if (w->bytes > w->max) {
    bd_err_set(e, m->output, 0, "the log's header alone (%lld bytes) exceeds the log size "
               "budget of %lld bytes (raise it with --max-log-size, or log fewer signals)",
               w->bytes, w->max);
    goto fail;
  }
  return w;
oom:
  bd_err_set(e, m->output, 0, "out of memory");
fail:
  bd_log_close(w, 0, NULL);
  return NULL;
}

int bd_log_row(bd_logw *w, double t, bd_err *e) {
  FILE *f = w->f;
  const bd_model *m = w->m;
  long long n = fprintf(f, "%.12g", t);
  int bad = n < 0;
  for (int i = 0; i < m->nlogs; i++) {
    const bd_logsig *L = &m->logs[i];
    for (int k = 0; k < L->width; k++) {
      int r = fprintf(f, ",%.12g", bd_unit_from_si(&L->unit, L->p[k]));
      bad |= r < 0;
      n += r;
    }
  }
  bad |= fputc('\n', f) == EOF;
  w->bytes += n + 1;
  if (bad) return bd_err_set(e, w->final, 0, "writing the log failed: %s", strerror(errno));
  if (w->bytes > w->max)
    return bd_err_set(e, w->final, 0,
                      "the log passed its size budget of %lld bytes at t=%g s; the run was "
                      "stopped and the partial log removed (raise the budget with "
                      "--max-log-size, log fewer signals or every Nth step with --decimation)",
                      w->max, t);
  return 0;
}

int bd_log_close(bd_logw *w, int commit, bd_err *e) {
  if (!w) return 0;
  int rc = 0;
  if (w->f) {
    if (fflush(w->f) != 0 || ferror(w->f)) {
      rc = -1;
      if (commit) bd_err_set(e, w->final, 0, "writing the log failed: %s", strerror(errno));
    }
    if (fclose(w->f) != 0 && rc == 0) {
      rc = -1;
      if (commit) bd_err_set(e, w->final, 0, "writing the log failed: %s", strerror(errno));
    }
  }
  if (w->tmp) {
    if (commit && rc == 0) {
      if (rename(w->tmp, w->final) != 0) {
        rc = bd_err_set(e, w->final, 0, "cannot write the log: %s", strerror(errno));
        unlink(w->tmp);
      }
    } else {
      unlink(w->tmp);
    }
  }
  free(w->buf);
  free(w->tmp);
  free(w->final);
  free(w);
  return rc;
}
