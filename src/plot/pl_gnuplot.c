/* pl_gnuplot.c: run gnuplot on a generated script with its data and picture in a temporary
 * directory (registered for removal on signals), then move the picture to the output (bd_out). */
#include "pl_gnuplot.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bd_out.h"
#include "bd_tmp.h"
#include "config.h"

extern char **environ;

const char *pl_gnuplot_path(void) {
  const char *s = getenv(PL_GNUPLOT_ENV);
  return s && *s ? s : GNUPLOT_PATH;
}

/* A regular file this process may execute (else errno says why). */
static int runnable(const char *path) {
  struct stat st;
  if (stat(path, &st) != 0) return 0;
  if (!S_ISREG(st.st_mode)) {
    errno = EACCES;
    return 0;
  }
  return access(path, X_OK) == 0;
}

int pl_gnuplot_find(const char *what, char *buf, size_t n, bd_err *e) {
  const char *gp = pl_gnuplot_path();
  int err = ENOENT;
  if (strchr(gp, '/')) {
    if (runnable(gp) && (size_t)snprintf(buf, n, "%s", gp) < n) return 0;
    err = errno;
  } else { /* a bare name: search $PATH, as a shell would */
    const char *path = getenv("PATH");
    for (const char *d = path && *path ? path : "/usr/bin:/bin"; *d;) {
      const size_t dl = strcspn(d, ":");
      const int k = dl ? snprintf(buf, n, "%.*s/%s", (int)dl, d, gp) : snprintf(buf, n, "./%s", gp);
      if (k > 0 && (size_t)k < n && runnable(buf))
        return 0;
      d += dl;
      if (*d == ':') d++;
    }
  }
  buf[0] = '\0';
  return bd_err_set(e, what, 0, "cannot run gnuplot (%s: %s); install the Debian package "
                    "gnuplot-nox, or name the program in %s", gp,
                    strchr(gp, '/') ? strerror(err) : "not found in PATH", PL_GNUPLOT_ENV);
}

const char *pl_quoted(const char *s, char *buf, size_t n) {
  assert(n >= 3);
  size_t k = 0;
  buf[k++] = '\'';
  for (; *s && k + 3 < n; s++) {
    if (*s == '\'') buf[k++] = '\'';
    if (*s == '\n' || *s == '\r') continue; /* a string literal is one line */
    buf[k++] = *s;
  }
  buf[k++] = '\'';
  buf[k] = '\0';
  return buf;
}

/* Remember a file made in the temporary directory (for pl_close). */
static int track(pl_plot *p, const char *name) {
  if (p->nfiles >= p->capfiles) {
    int nc = p->capfiles ? 2 * p->capfiles : 8;
    char **nf = realloc(p->files, sizeof(char *) * (size_t)nc);
    if (!nf) return -1;
    p->files = nf;
    p->capfiles = nc;
  }
  if (!(p->files[p->nfiles] = strdup(name))) return -1;
  p->nfiles++;
  char path[4096];
  if ((size_t)snprintf(path, sizeof path, "%s/%s", p->dir, name) < sizeof path)
    bd_tmp_add(path, 0);
  return 0;
}

pl_plot *pl_open(const char *out, int width, int height, bd_err *e) {
  assert(out && width > 0 && height > 0);
  const char *dot = strrchr(out, '.');
  pl_format fmt;
  if (dot && !strcasecmp(dot, ".png"))
    fmt = PL_PNG;
  else if (dot && !strcasecmp(dot, ".svg"))
    fmt = PL_SVG;
  else if (dot && !strcasecmp(dot, ".pdf"))
    fmt = PL_PDF;
  else {
    bd_err_set(e, out, 0, "unknown picture format (the name must end in .png, .svg or .pdf)");
    return NULL;
  }
  char gp[4096];
  if (pl_gnuplot_find(out, gp, sizeof gp, e)) return NULL;
  pl_plot *p = calloc(1, sizeof *p);
  if (!p || !(p->out = strdup(out)) || !(p->gnuplot = strdup(gp))) goto oom;
  p->fmt = fmt;
  p->width = width;
  p->height = height;
  const char *tmp = getenv("TMPDIR");
  if (asprintf(&p->dir, "%s/alphasim-plot.XXXXXX", tmp && *tmp ? tmp : "/tmp") < 0) {
    p->dir = NULL;
    goto oom;
  }
  if (!bd_tmp_mkdtemp(p->dir)) {
    bd_err_set(e, out, 0, "cannot make a temporary directory for gnuplot: %s", strerror(errno));
    free(p->dir);
    p->dir = NULL;
    pl_close(p);
    return NULL;
  }
  p->script = open_memstream(&p->body, &p->bodylen);
  if (!p->script) goto oom;
  return p;
oom:
  bd_err_set(e, out, 0, "out of memory");
  pl_close(p);
  return NULL;
}

void pl_close(pl_plot *p) {
  if (!p) return;
  if (p->script) fclose(p->script);
  free(p->body);
  for (int i = 0; i < p->nfiles; i++) {
    char *path = NULL;
    if (p->dir && asprintf(&path, "%s/%s", p->dir, p->files[i]) >= 0) {
      unlink(path);
      bd_tmp_remove(path);
      free(path);
    }
    free(p->files[i]);
  }
  free(p->files);
  if (p->dir) {
    rmdir(p->dir);
    bd_tmp_remove(p->dir);
  }
  free(p->dir);
  free(p->gnuplot);
  free(p->out);
  free(p);
}

FILE *pl_data(pl_plot *p, const char *name, char *path, size_t n, bd_err *e) {
  assert(p && name && !strchr(name, '/'));
  if ((size_t)snprintf(path, n, "%s/%s", p->dir, name) >= n) {
    bd_err_set(e, p->out, 0, "temporary path too long");
    return NULL;
  }
  for (int i = 0; i < p->nfiles; i++) assert(strcmp(p->files[i], name) != 0);
  if (track(p, name)) {
    bd_err_set(e, p->out, 0, "out of memory");
    return NULL;
  }
  FILE *f = fopen(path, "w");
  if (!f) bd_err_set(e, p->out, 0, "cannot write %s: %s", path, strerror(errno));
  return f;
}

void pl_cmd(pl_plot *p, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfprintf(p->script, fmt, ap);
  va_end(ap);
}

/* The first line of gnuplot's messages that reports an error (or the last line) in buf. */
static void first_error(const char *path, char *buf, size_t n) {
  buf[0] = '\0';
  FILE *f = fopen(path, "r");
  if (!f) return;
  char line[512];
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\r\n")] = '\0';
    const char *s = line;
    while (*s == ' ' || *s == '\t' || *s == '^') s++;
    if (!*s) continue;
    snprintf(buf, n, "%s", s);
    if (strstr(s, "rror") || strstr(s, "line ")) break;
  }
  fclose(f);
}

int pl_run(pl_plot *p, bd_err *e) {
  char q[4096], script[4096], msgs[4096], pic[4096];
  int rc = -1;
  if (fflush(p->script) != 0) return bd_err_set(e, p->out, 0, "out of memory");
  snprintf(script, sizeof script, "%s/plot.gp", p->dir);
  snprintf(msgs, sizeof msgs, "%s/gnuplot.txt", p->dir);
  snprintf(pic, sizeof pic, "%s/picture", p->dir);
  if (track(p, "plot.gp") || track(p, "gnuplot.txt") || track(p, "picture"))
    return bd_err_set(e, p->out, 0, "out of memory");
  FILE *f = fopen(script, "w");
  if (!f) return bd_err_set(e, p->out, 0, "cannot write the gnuplot script: %s", strerror(errno));
  fprintf(f, "# generated by alphasim\nset encoding utf8\n");
  if (p->fmt == PL_PNG)
    fprintf(f, "set terminal pngcairo size %d,%d font 'DejaVu Sans,10' noenhanced\n", p->width,
            p->height);
  else if (p->fmt == PL_PDF) /* for reports: the pixel size at 100 per inch */
    fprintf(f, "set terminal pdfcairo size %gin,%gin font 'DejaVu Sans,9' noenhanced\n",
            p->width / 100.0, p->height / 100.0);
  else
    fprintf(f, "set terminal svg size %d,%d font 'DejaVu Sans,10' noenhanced background "
            "'white'\n", p->width, p->height);
  fprintf(f, "set output %s\n", pl_quoted(pic, q, sizeof q));
  fwrite(p->body, 1, p->bodylen, f);
  fprintf(f, "\nunset output\n");
  const int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return bd_err_set(e, p->out, 0, "cannot write the gnuplot script: %s", strerror(errno));
  /* gnuplot SCRIPT, its standard output discarded, its messages into msgs */
  const char *gp = pl_gnuplot_path();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, msgs, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  char *argv[] = {(char *)"gnuplot", script, NULL};
  pid_t pid;
  /* registered before a signal can end us: the handler kills it before removing its files */
  sigset_t old;
  bd_tmp_block(&old);
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  posix_spawnattr_setsigmask(&at, &old);
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK);
  int st = posix_spawn(&pid, p->gnuplot, &fa, &at, argv, environ);
  if (!st) bd_tmp_add_child(pid);
  bd_tmp_unblock(&old);
  posix_spawnattr_destroy(&at);
  posix_spawn_file_actions_destroy(&fa);
  if (st)
    return bd_err_set(e, p->out, 0, "cannot run gnuplot (%s: %s); install the Debian package "
                      "gnuplot-nox, or name the program in %s", gp, strerror(st), PL_GNUPLOT_ENV);
  int status;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      bd_tmp_remove_child(pid);
      return bd_err_set(e, p->out, 0, "waiting for gnuplot: %s", strerror(errno));
    }
  bd_tmp_remove_child(pid);
  char why[600];
  first_error(msgs, why, sizeof why);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && !why[0])
    return bd_err_set(e, p->out, 0, "cannot run gnuplot (%s); install the Debian package "
                      "gnuplot-nox, or name the program in %s", gp, PL_GNUPLOT_ENV);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFSIGNALED(status))
      return bd_err_set(e, p->out, 0, "gnuplot (%s) was killed by signal %d", gp,
                        WTERMSIG(status));
    return bd_err_set(e, p->out, 0, "gnuplot (%s) failed (exit %d): %s", gp, WEXITSTATUS(status),
                      why[0] ? why : "no message");
  }
  struct stat sb;
  if (stat(pic, &sb) != 0 || sb.st_size == 0)
    return bd_err_set(e, p->out, 0, "gnuplot (%s) wrote no picture%s%s", gp, why[0] ? ": " : "",
                      why);
  rc = bd_out_move(pic, p->out, NULL, 0, e);
  return rc;
}
