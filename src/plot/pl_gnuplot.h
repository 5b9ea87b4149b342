/* pl_gnuplot.h: pictures drawn by gnuplot from a generated script and data files kept in a
 * temporary directory; PNG or SVG by the output's extension, written through bd_out.h. */
#ifndef PL_GNUPLOT_H
#define PL_GNUPLOT_H

#include <stddef.h>
#include <stdio.h>

#include "bd_err.h"

/* The environment variable that overrides the gnuplot executable (GNUPLOT_PATH otherwise). */
#define PL_GNUPLOT_ENV "ALPHASIM_GNUPLOT"

typedef enum pl_format { PL_PNG, PL_SVG, PL_PDF } pl_format;

typedef struct pl_plot {
  char *out;        /* the picture's path */
  char *gnuplot;    /* the executable found by pl_gnuplot_find */
  pl_format fmt;    /* from the extension of out */
  int width;        /* pixels */
  int height;       /* pixels */
  char *dir;        /* temporary directory (script, data files, gnuplot's messages) */
  char **files;     /* names of the files made in dir, removed by pl_close */
  int nfiles, capfiles;
  char *body;       /* the script after the terminal lines (an open_memstream buffer) */
  size_t bodylen;
  FILE *script;     /* writes into body */
} pl_plot;

/* Start a picture for out (extension .png, .svg or .pdf, case-insensitive), width x height pixels.
 * Finds gnuplot (pl_gnuplot_find), makes the temporary directory (removed on signals too,
 * bd_tmp.h). NULL with "OUT: ..." on error. */
pl_plot *pl_open(const char *out, int width, int height, bd_err *e);

/* Remove the temporary directory and its files, free p (NULL allowed). */
void pl_close(pl_plot *p);

/* Create the data file name (a plain name, no '/') in the temporary directory, open for
 * writing; its full path (for the script, see pl_quoted) in path (size n). The caller fcloses
 * it before pl_run. NULL with a message on error. */
FILE *pl_data(pl_plot *p, const char *name, char *path, size_t n, bd_err *e);

/* Append printf-formatted text to the script (after the terminal and output lines). */
void pl_cmd(pl_plot *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* s as a gnuplot single-quoted string literal (a quote is doubled) in buf (size n). */
const char *pl_quoted(const char *s, char *buf, size_t n);

/* The gnuplot executable: $ALPHASIM_GNUPLOT if set and not empty, else GNUPLOT_PATH. */
const char *pl_gnuplot_path(void);
/* Find it (a name without '/' in $PATH) and check it can be run, before any work is done: its
 * path in buf (size n), or -1 with "WHAT: cannot run gnuplot (...)". */
int pl_gnuplot_find(const char *what, char *buf, size_t n, bd_err *e);

/* Run gnuplot on the script: terminal (pngcairo or svg, UTF-8, DejaVu Sans), output to a file
 * in the temporary directory, then the body; on success the picture is moved to out
 * (bd_out_move: renamed or copied; through symlinks; devices and FIFOs in place). -1 with
 * "OUT: ..." when gnuplot is missing, fails (its first error line is quoted) or writes
 * nothing; no file is left at out then. The caller refuses its inputs as out first. */
int pl_run(pl_plot *p, bd_err *e);

#endif
