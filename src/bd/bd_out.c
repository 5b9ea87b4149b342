/* bd_out.c: output files: refuse inputs, follow symlinks, write regular files through a
 * temporary renamed at commit and everything else in place, checking every write and close. */
#include "bd_out.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bd_tmp.h"

#define OUT_BUF (1 << 20) /* stdio buffer of a file output (logs are written row by row) */
#define MAX_LINKS 40      /* symlinks followed, as the kernel does */

struct bd_out {
  FILE *f;       /* the stream written */
  char *path;    /* as given (messages, the notice) */
  char *target;  /* path with its symlinks followed; NULL for standard output */
  char *tmp;     /* temporary beside target (regular files), renamed at commit; else NULL */
  char *buf;     /* stdio buffer of f, or NULL */
  int is_stdout; /* "-": f is stdout, flushed but not closed */
};

/* Process state (see bd_out_set_notice). */
static FILE *notice;

void bd_out_set_notice(FILE *f) { notice = f; }

int bd_out_is_stdout(const char *path) { return path && !strcmp(path, "-"); }

/* The directory part of path ("." when it has none), malloc'd. */
static char *dir_of(const char *path) {
  const char *s = strrchr(path, '/');
  if (!s) return strdup(".");
  if (s == path) return strdup("/");
  return strndup(path, (size_t)(s - path));
}

char *bd_out_target(const char *path) {
  assert(path);
  char *p = strdup(path);
  for (int hop = 0; p && hop <= MAX_LINKS; hop++) {
    struct stat st;
    if (lstat(p, &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    char link[PATH_MAX];
    const ssize_t n = readlink(p, link, sizeof link - 1);
    if (n <= 0) return p; /* changed under us: let open() report it */
    link[n] = '\0';
    char *next = NULL;
    if (link[0] == '/') {
      next = strdup(link);
    } else if (!strchr(p, '/')) {
      next = strdup(link);
    } else {
      char *d = dir_of(p);
      if (d && asprintf(&next, "%s/%s", d, link) < 0) next = NULL;
      free(d);
    }
    free(p);
    p = next;
  }
  free(p);
  errno = ELOOP;
  return NULL;
}

int bd_out_inside(const char *path, const char *dir) {
  char *t = bd_out_target(path);
  if (!t) return -1;
  char *d = dir_of(t);
  char *rt = d ? realpath(d, NULL) : NULL;
  char *rd = realpath(dir, NULL);
  int in = -1;
  if (rt && rd) {
    const size_t n = strlen(rd);
    in = !strncmp(rt, rd, n) && (rt[n] == '\0' || rt[n] == '/' || (n == 1 && rd[0] == '/'));
  }
  free(rd);
  free(rt);
  free(d);
  free(t);
  return in;
}

int bd_out_check(const char *path, const char *const *inputs, int n, bd_err *e) {
  assert(path);
  if (!*path) return bd_err_set(e, NULL, 0, "an output file name is empty");
  if (bd_out_is_stdout(path)) return 0;
  struct stat st;
  if (stat(path, &st) != 0) return 0; /* a new file (or a link to one) */
  if (S_ISDIR(st.st_mode)) return bd_err_set(e, path, 0, "cannot write: is a directory");
  if (S_ISSOCK(st.st_mode)) return bd_err_set(e, path, 0, "cannot write: is a socket");
  for (int i = 0; i < n; i++) {
    struct stat si;
    if (!inputs[i] || stat(inputs[i], &si) != 0) continue;
    if (si.st_dev == st.st_dev && si.st_ino == st.st_ino)
      return bd_err_set(e, path, 0, "refusing to write over %s, an input of this command; "
                        "name another output file", inputs[i]);
  }
  return 0;
}

/* The permissions of a new file: the umask's. */
static mode_t new_mode(void) {
  const mode_t um = umask(0);
  umask(um);
  return 0666 & ~um;
}

/* Make a rename in the directory of file durable (best effort). */
static void sync_dir(const char *file) {
  char *d = dir_of(file);
  if (!d) return;
  const int fd = open(d, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)fsync(fd);
    close(fd);
  }
  free(d);
}

static void announce(const char *path, const char *target) {
  if (!notice) return;
  if (target && strcmp(path, target))
    fprintf(notice, "wrote %s (through the link, to %s)\n", path, target);
  else
    fprintf(notice, "wrote %s\n", path);
  fflush(notice);
}

void bd_out_abort(bd_out *o) {
  if (!o) return;
  if (o->f && !o->is_stdout) fclose(o->f);
  if (o->tmp) {
    unlink(o->tmp);
    bd_tmp_remove(o->tmp);
  }
  free(o->tmp);
  free(o->buf);
  free(o->target);
  free(o->path);
  free(o);
}

bd_out *bd_out_open(const char *path, const char *const *inputs, int n, bd_err *e) {
  if (bd_out_check(path, inputs, n, e)) return NULL;
  bd_out *o = calloc(1, sizeof *o);
  if (!o || !(o->path = strdup(path))) goto oom;
  if (bd_out_is_stdout(path)) {
    o->is_stdout = 1;
    o->f = stdout;
    return o;
  }
  if (!(o->target = bd_out_target(path))) {
    bd_err_set(e, path, 0, "cannot write: %s", strerror(errno));
    goto fail;
  }
  struct stat st;
  const int exists = stat(o->target, &st) == 0;
  int fd;
  if (exists && !S_ISREG(st.st_mode)) { /* a device or FIFO: in place */
    fd = open(o->target, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
      bd_err_set(e, path, 0, "cannot write: %s", strerror(errno));
      goto fail;
    }
  } else {
    if (asprintf(&o->tmp, "%s.tmp.XXXXXX", o->target) < 0) {
      o->tmp = NULL;
      goto oom;
    }
    fd = bd_tmp_mkstemp(o->tmp);
    if (fd < 0) {
      bd_err_set(e, path, 0, "cannot write: %s", strerror(errno));
      free(o->tmp);
      o->tmp = NULL;
      goto fail;
    }
    /* mkstemp makes 0600 files: the replaced file's permissions, else the umask's */
    if (fchmod(fd, exists ? st.st_mode & 07777 : new_mode()) != 0) { /* not fatal */
    }
  }
  if (!(o->f = fdopen(fd, "w"))) {
    close(fd);
    goto oom;
  }
  if ((o->buf = malloc(OUT_BUF))) setvbuf(o->f, o->buf, _IOFBF, OUT_BUF);
  return o;
oom:
  bd_err_set(e, path, 0, "out of memory");
fail:
  bd_out_abort(o);
  return NULL;
}

FILE *bd_out_file(const bd_out *o) { return o->f; }

const char *bd_out_path(const bd_out *o) { return o->path; }

int bd_out_commit(bd_out *o, bd_err *e) {
  assert(o && o->f);
  int err = 0;
  errno = 0;
  if (fflush(o->f) != 0 || ferror(o->f)) err = errno ? errno : EIO;
  if (o->is_stdout) {
    if (err) bd_err_set(e, "standard output", 0, "cannot write: %s", strerror(err));
    bd_out_abort(o);
    return err ? -1 : 0;
  }
  if (!err && o->tmp && fsync(fileno(o->f)) != 0) err = errno;
  const int cr = fclose(o->f);
  o->f = NULL;
  if (cr != 0 && !err) err = errno ? errno : EIO;
  if (!err && o->tmp) {
    if (rename(o->tmp, o->target) != 0) {
      err = errno;
    } else {
      bd_tmp_remove(o->tmp);
      free(o->tmp);
      o->tmp = NULL;
      sync_dir(o->target);
    }
  }
  if (err)
    bd_err_set(e, o->path, 0, "cannot write: %s", strerror(err));
  else
    announce(o->path, o->target);
  bd_out_abort(o);
  return err ? -1 : 0;
}

int bd_out_write(const char *path, const void *buf, size_t n, const char *const *inputs,
                 int ninputs, bd_err *e) {
  bd_out *o = bd_out_open(path, inputs, ninputs, e);
  if (!o) return -1;
  if (n && fwrite(buf, 1, n, o->f) != n) {
    bd_err_set(e, path, 0, "cannot write: %s", strerror(errno ? errno : EIO));
    bd_out_abort(o);
    return -1;
  }
  return bd_out_commit(o, e);
}

/* Copy src into o and commit it. */
static int copy_into(const char *src, bd_out *o, bd_err *e) {
  FILE *in = fopen(src, "rb");
  if (!in) {
    bd_err_set(e, src, 0, "cannot read: %s", strerror(errno));
    bd_out_abort(o);
    return -1;
  }
  char buf[65536];
  size_t k;
  int bad = 0;
  while (!bad && (k = fread(buf, 1, sizeof buf, in)) > 0)
    if (fwrite(buf, 1, k, o->f) != k) bad = 1;
  if (ferror(in)) {
    bd_err_set(e, src, 0, "cannot read: %s", strerror(errno ? errno : EIO));
    bad = 2;
  }
  fclose(in);
  if (bad) {
    if (bad == 1) bd_err_set(e, o->path, 0, "cannot write: %s", strerror(errno ? errno : EIO));
    bd_out_abort(o);
    return -1;
  }
  return bd_out_commit(o, e);
}

int bd_out_move(const char *src, const char *path, const char *const *inputs, int ninputs,
                bd_err *e) {
  assert(src && path);
  int rc = -1;
  char *target = NULL;
  if (bd_out_check(path, inputs, ninputs, e)) goto done;
  if (!bd_out_is_stdout(path)) {
    if (!(target = bd_out_target(path))) {
      bd_err_set(e, path, 0, "cannot write: %s", strerror(errno));
      goto done;
    }
    struct stat st;
    const int exists = stat(target, &st) == 0;
    if (!exists || S_ISREG(st.st_mode)) {
      if (chmod(src, exists ? st.st_mode & 07777 : new_mode()) != 0) { /* not fatal */
      }
      const int fd = open(src, O_RDONLY | O_CLOEXEC);
      if (fd >= 0) { /* durable before it replaces anything */
        const int sr = fsync(fd);
        close(fd);
        if (sr != 0) {
          bd_err_set(e, path, 0, "cannot write: %s", strerror(errno));
          goto done;
        }
      }
      if (rename(src, target) == 0) {
        sync_dir(target);
        announce(path, target);
        rc = 0;
        goto done;
      }
      if (errno != EXDEV) {
        bd_err_set(e, path, 0, "cannot write: %s", strerror(errno));
        goto done;
      }
    }
  }
  bd_out *o = bd_out_open(path, NULL, 0, e); /* another file system, a device, a FIFO, "-" */
  if (o) rc = copy_into(src, o, e);
done:
  unlink(src);
  free(target);
  return rc;
}
