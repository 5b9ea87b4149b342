/* pl_diff.h: the BSFC difference of two engine maps over speed and torque, drawn with gnuplot
 * (the paper's Figure 11: the effect of the scaling adjustments; Table 5 comparisons). */
#ifndef PL_DIFF_H
#define PL_DIFF_H

#include "en_scale.h"
#include "pl_gnuplot.h"

typedef struct pl_diff_opts {
  const char *title;    /* picture title (NULL: none) */
  const char *label_a;  /* legend of map a's WOT curve */
  const char *label_b;  /* legend of map b's WOT curve */
} pl_diff_opts;

/* Add d (percent, coloured, contours) and both WOT curves to p's script; run it with pl_run.
 * -1 with a message on error. */
int pl_diff(pl_plot *p, const en_diff *d, const pl_diff_opts *o, bd_err *e);

#endif
