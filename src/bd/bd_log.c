/* bd_log.c: streaming CSV log writer (time[s] first, units in every header), through bd_out. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bd_model.h"
#include "bd_out.h"

struct bd_logw {
  bd_out *out;    /* the CSV (bd_out.h: temporary renamed at commit, or in place) */
  FILE *f;        /* its stream */
  bd_model *m;
  long long bytes; /* written so far (header and rows) */
  long long max;   /* the size budget, bytes */
};

static long long put_name(FILE *f, const char *s) {
  long long n = 0;
  for (; *s; s++, n++) fputc(*s == ',' || *s == '"' || *s == '\n' ? '_' : *s, f);
  return n;
}

/* A log the diagram names (<logging file>) must stay in the diagram's directory tree: the
 * loader refused absolute names and '..'; symbolic links are followed here, at the write. */
static int check_inside(const bd_model *m, bd_err *e) {
  const char *root = m->output_from;
  const char *slash = strrchr(root, '/');
  char *dir = slash ? strndup(root, (size_t)(slash - root) + 1) : strdup(".");
  if (!dir) return bd_err_set(e, root, m->output_line, "out of memory");
  const int in = bd_out_inside(m->output, dir);
  free(dir);
  if (in == 0)
    return bd_err_set(e, root, m->output_line, "<logging file>: %s leads outside the diagram's "
                      "directory (through a symbolic link); a diagram may only write below its "
                      "own directory (give -o on the command line to write elsewhere)",
                      m->output);
  return 0; /* inside, or its directory does not exist (the open says so) */
}

bd_logw *bd_log_open(bd_model *m, bd_err *e) {
  if (m->output_from && check_inside(m, e)) return NULL;
  bd_logw *w = calloc(1, sizeof *w);
  int n = 0;
  const char **in = bd_model_inputs(m, &n);
  if (!w || !in) {
    free(w);
    free(in);
    bd_err_set(e, m->output, 0, "out of memory");
    return NULL;
  }
  w->m = m;
  w->out = bd_out_open(m->output, in, n, e);
  free(in);
  if (!w->out) {
    free(w);
    return NULL;
  }
  w->max = m->opts.max_log_bytes > 0 ? m->opts.max_log_bytes : BD_MAX_LOG_BYTES;
  w->f = bd_out_file(w->out);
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
    bd_log_close(w, 0, NULL);
    return NULL;
  }
  return w;
}

int bd_log_row(bd_logw *w, double t, bd_err *e) {
  FILE *f = w->f;
  const bd_model *m = w->m;
  long long n = fprintf(f, "%.12g", t);
  for (int i = 0; i < m->nlogs; i++) {
    const bd_logsig *L = &m->logs[i];
    for (int k = 0; k < L->width; k++) n += fprintf(f, ",%.12g", bd_unit_from_si(&L->unit, L->p[k]));
  }
  fputc('\n', f);
  w->bytes += n + 1;
  if (ferror(f)) /* a full disk: stop now, not at the end of the run */
    return bd_err_set(e, bd_out_path(w->out), 0, "cannot write: %s", strerror(errno ? errno : EIO));
  if (w->bytes > w->max)
    return bd_err_set(e, bd_out_path(w->out), 0,
                      "the log passed its size budget of %lld bytes at t=%g s; the run was "
                      "stopped and the partial log removed (raise the budget with "
                      "--max-log-size, log fewer signals or every Nth step with --decimation)",
                      w->max, t);
  return 0;
}

int bd_log_close(bd_logw *w, int commit, bd_err *e) {
  if (!w) return 0;
  int rc = 0;
  if (commit)
    rc = bd_out_commit(w->out, e);
  else
    bd_out_abort(w->out);
  free(w);
  return rc;
}
