/* pl_diff.c: the BSFC-difference contour map of two engine maps (gnuplot script and data). */
#include "pl_diff.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>

/* Close a data file: nonzero when a write or the close failed. */
static int close_data(FILE *f) {
  const int bad = ferror(f);
  return fclose(f) != 0 || bad;
}

/* A contour step (percent) giving about 4 to 12 levels over span. */
static double level_step(double span) {
  static const double steps[] = {0.25, 0.5, 1, 2, 5, 10, 20};
  for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++)
    if (span / steps[i] <= 12) return steps[i];
  return 50;
}

int pl_diff(pl_plot *p, const en_diff *d, const pl_diff_opts *o, bd_err *e) {
  assert(p && d && o && d->n > 0);
  char path[4096], q[4096];
  FILE *f = pl_data(p, "diff.dat", path, sizeof path, e);
  if (!f) return -1;
  for (int i = 0; i < d->nw; i++) {
    for (int j = 0; j < d->nt; j++)
      fprintf(f, "%.6g %.6g %.6g\n", d->w[i] / EN_RPM, d->T[j], 100 * d->d[(long)i * d->nt + j]);
    fputc('\n', f);
  }
  if (close_data(f)) return bd_err_set(e, p->out, 0, "cannot write the plot data");
  pl_cmd(p, "diff = %s\n", pl_quoted(path, q, sizeof q));
  if (!(f = pl_data(p, "wot.dat", path, sizeof path, e))) return -1;
  for (int i = 0; i < d->nw; i++)
    fprintf(f, "%.6g %.6g %.6g\n", d->w[i] / EN_RPM, d->wot_a[i], d->wot_b[i]);
  if (close_data(f)) return bd_err_set(e, p->out, 0, "cannot write the plot data");
  pl_cmd(p, "wot = %s\n", pl_quoted(path, q, sizeof q));
  /* a symmetric colour range around 0: blue less fuel, red more */
  const double lim = fmax(fmax(fabs(100 * d->min), fabs(100 * d->max)), 0.5);
  const double st = level_step(2 * lim), top = st * ceil(lim / st);
  if (o->title) pl_cmd(p, "set title %s\n", pl_quoted(o->title, q, sizeof q));
  pl_cmd(p,
         "set view map\n"
         "set pm3d border retrace\n"
         "set contour base\n"
         "set cntrparam linear\n"
         "set cntrparam levels incremental %g,%g,%g\n"
         "set cntrlabel onecolor format '%%.4g' font ',8' start 12 interval 60\n"
         "set style textbox opaque noborder margins 0.5,0.5\n"
         "set xlabel 'engine speed [rpm]'\n"
         "set ylabel 'brake torque [N·m]'\n"
         "set cblabel 'BSFC difference [%%] (positive: more fuel)'\n"
         "set palette defined (-1 '#2166ac', -0.5 '#92c5de', 0 '#f7f7f7', 0.5 '#f4a582', "
         "1 '#b2182b')\n"
         "set cbrange [%g:%g]\n"
         "set palette maxcolors %d\n"
         "set xrange [%g:%g]\n"
         "set yrange [0:%g]\n"
         "set xtics nomirror out\n"
         "set ytics nomirror out\n"
         "set grid xtics ytics front lc rgb '#b0b0b0' lw 0.5 dt 3\n"
         "set bmargin 6\nset key at screen 0.45,0.075 center center horizontal samplen 2 width 2\n",
         -top, st, top, -top, top, (int)(2 * top / st + 0.5), d->w[0] / EN_RPM,
         d->w[d->nw - 1] / EN_RPM, 1.04 * d->T[d->nt - 1]);
  char la[512], lb[512];
  pl_quoted(o->label_a ? o->label_a : "WOT a", la, sizeof la);
  pl_quoted(o->label_b ? o->label_b : "WOT b", lb, sizeof lb);
  pl_cmd(p, "splot diff using 1:2:3 with pm3d nocontour notitle, \\\n"
            "  diff using 1:2:3 with lines nosurface lc rgb '#202020' lw 0.7 notitle, \\\n"
            "  diff using 1:2:3 with labels nosurface boxed notitle, \\\n"
            "  wot using 1:2:(0) with lines nocontour lw 2.5 lc rgb 'black' title %s, \\\n"
            "  wot using 1:3:(0) with lines nocontour lw 2 dt 2 lc rgb 'black' title %s\n",
            la, lb);
  return 0;
}
