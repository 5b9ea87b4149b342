/* bd_out.h: the one way alphasim writes a file: never over an input (device and inode),
 * regular files atomically (a temporary beside the target, fsync'd and renamed), symlinks
 * written through to their target, devices, FIFOs and "-" (standard output) written in place;
 * every write and close checked. */
#ifndef BD_OUT_H
#define BD_OUT_H

#include <stddef.h>
#include <stdio.h>

#include "bd_err.h"

typedef struct bd_out bd_out;

/* Nonzero for "-", which names standard output. */
int bd_out_is_stdout(const char *path);

/* The file that writing path reaches: path with its symlinks followed (also a dangling one, to
 * the file it would create). malloc'd; NULL when out of memory or after 40 links. */
char *bd_out_target(const char *path);

/* 1 when writing path would write inside directory dir (both by realpath, symlinks followed:
 * the target's directory is dir or below it), 0 when outside, -1 when the target's directory
 * does not exist (or links loop). For the outputs a diagram names. */
int bd_out_inside(const char *path, const char *dir);

/* Check that path may be written by a command that reads inputs[0..n-1] (NULL entries are
 * skipped): -1 with "PATH: ..." when it is one of them (the same device and inode: any name, a
 * hard link or a symlink to it), a directory or a socket. "-" always passes. */
int bd_out_check(const char *path, const char *const *inputs, int n, bd_err *e);

/* Open path for writing after bd_out_check. A regular or new file is written to a temporary
 * TARGET.tmp.XXXXXX beside its target (mode: the replaced file's, else 0666 & ~umask),
 * registered for removal on signals (bd_tmp.h); anything else in place. NULL with "PATH: ..." */
bd_out *bd_out_open(const char *path, const char *const *inputs, int n, bd_err *e);
/* The stream to write to. */
FILE *bd_out_file(const bd_out *o);
/* The path as given to bd_out_open. */
const char *bd_out_path(const bd_out *o);
/* Flush, fsync and close (each checked), rename the temporary over the target and announce the
 * file (bd_out_set_notice). Frees o, and removes the temporary on failure: -1 with "PATH: cannot
 * write: REASON"; a replaced file is then as it was. */
int bd_out_commit(bd_out *o, bd_err *e);
/* Give up: remove the temporary, free o (NULL allowed). Nothing at path changes (a device or
 * FIFO has had what was written). */
void bd_out_abort(bd_out *o);

/* The whole of buf (n bytes) to path, as open + write + commit. */
int bd_out_write(const char *path, const void *buf, size_t n, const char *const *inputs,
                 int ninputs, bd_err *e);
/* Move the finished file src (a temporary of the caller's, regular) to path: renamed when the
 * target is a regular or new file on the same file system (with the target's mode or the
 * umask's), else copied through bd_out_open. src is gone afterwards either way. */
int bd_out_move(const char *src, const char *path, const char *const *inputs, int ninputs,
                bd_err *e);

/* Where bd_out_commit and bd_out_move announce "wrote PATH" (NULL: nowhere, the default; the
 * command line sets stderr unless -q). Not for standard output itself. Process state. */
void bd_out_set_notice(FILE *f);

#endif
