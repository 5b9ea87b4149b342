/* pl_map.c: the brake-thermal-efficiency contour map of an engine map (gnuplot script and data). */
#include "pl_map.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>

#define NW 120 /* BTE samples across speed */
#define NT 120 /* BTE samples across torque, from 0 to the highest WOT torque */

/* Close a data file: nonzero when a write or the close failed. */
static int close_data(FILE *f) {
  const int bad = ferror(f);
  return fclose(f) != 0 || bad;
}

int pl_map(pl_plot *p, const en_map *m, const pl_map_opts *o, bd_err *e) {
  assert(p && m && o && o->lhv > 0);
  const bk_table *t = m->fuel;
  const int ns = t->len[0];
  const double w0 = t->bp[0][0], w1 = t->bp[0][ns - 1];
  double tmax = 0, tmin = 0;
  for (int i = 0; i < ns; i++) {
    if (m->wot[i] > tmax) tmax = m->wot[i];
    if (m->ct[i] < tmin) tmin = m->ct[i];
  }
  if (!(tmax > 0)) return bd_err_set(e, p->out, 0, "the map's WOT torque is nowhere positive");
  char path[4096], q[4096];
  /* BTE samples: one block per speed, NaN above WOT */
  FILE *f = pl_data(p, "bte.dat", path, sizeof path, e);
  if (!f) return -1;
  double peak = 0, pw = 0, pT = 0;
  for (int i = 0; i <= NW; i++) {
    const double w = w0 + (w1 - w0) * i / NW, wot = en_map_wot(m, w);
    for (int j = 1; j <= NT; j++) {
      const double T = tmax * j / NT;
      double b = NAN;
      if (T <= wot) {
        b = 100 * T * w / (en_map_fuel(m, w, T) * o->lhv);
        if (b > peak) {
          peak = b;
          pw = w;
          pT = T;
        }
      }
      fprintf(f, "%.6g %.6g %.6g\n", w / EN_RPM, T, b);
    }
    fputc('\n', f);
  }
  if (close_data(f)) return bd_err_set(e, p->out, 0, "cannot write the plot data");
  pl_cmd(p, "bte = %s\n", pl_quoted(path, q, sizeof q));
  if (!(f = pl_data(p, "envelope.dat", path, sizeof path, e))) return -1;
  for (int i = 0; i < ns; i++) fprintf(f, "%.6g %.6g %.6g\n", t->bp[0][i] / EN_RPM, m->wot[i], m->ct[i]);
  if (close_data(f)) return bd_err_set(e, p->out, 0, "cannot write the plot data");
  pl_cmd(p, "envelope = %s\n", pl_quoted(path, q, sizeof q));
  const int points = o->w && o->T && o->n > 0;
  if (points) {
    if (!(f = pl_data(p, "points.dat", path, sizeof path, e))) return -1;
    for (int i = 0; i < o->n; i++) fprintf(f, "%.6g %.6g\n", o->w[i] / EN_RPM, o->T[i]);
    if (close_data(f)) return bd_err_set(e, p->out, 0, "cannot write the plot data");
    pl_cmd(p, "points = %s\n", pl_quoted(path, q, sizeof q));
  }
  const double lo = peak >= 20 ? 10 : 2, hi = 2 * floor(peak / 2);
  const double span = tmax - tmin;
  const double lab = peak >= 20 ? 20 : lo; /* labels on the contours from this level up */
  if (o->title) pl_cmd(p, "set title %s\n", pl_quoted(o->title, q, sizeof q));
  pl_cmd(p,
         "set view map\n"
         "set pm3d border retrace\n"
         "set contour base\n"
         "set cntrparam linear\n"
         "set cntrparam levels incremental %g,2,%g\n"
         "set cntrlabel onecolor format '%%.0f' font ',8' start 12 interval 60\n"
         "set style textbox opaque noborder margins 0.5,0.5\n"
         "set xlabel 'engine speed [rpm]'\n"
         "set ylabel 'brake torque [N·m]'\n"
         "set cblabel 'brake thermal efficiency [%%] (LHV %.2f MJ/kg)'\n"
         "set palette defined (0 '#f7fbff', 1 '#deebf7', 2 '#9ecae1', 3 '#4292c6', 4 '#2171b5')\n"
         "set cbrange [0:%g]\n"
         "set palette maxcolors %d\n"
         "set cbtics 4\n"
         "set xrange [%g:%g]\n"
         "set yrange [%g:%g]\n"
         "set xtics nomirror out\n"
         "set ytics nomirror out\n"
         "set mxtics 2\n"
         "set grid xtics ytics front lc rgb '#b0b0b0' lw 0.5 dt 3\n"
         "set bmargin 6\nset key at screen 0.45,0.075 center center horizontal maxrows 2 samplen 2 width 2\n",
         lo, hi > lo ? hi : lo, o->lhv / 1e6, 2 * ceil(peak / 2), (int)ceil(peak / 2), w0 / EN_RPM, w1 / EN_RPM,
         tmin - 0.06 * span, tmax + 0.06 * span);
  if (!(f = pl_data(p, "peak.dat", path, sizeof path, e))) return -1;
  fprintf(f, "%.6g %.6g 0\n", pw / EN_RPM, pT);
  if (close_data(f)) return bd_err_set(e, p->out, 0, "cannot write the plot data");
  pl_cmd(p, "peak = %s\n", pl_quoted(path, q, sizeof q));
  char pk[160];
  snprintf(pk, sizeof pk, "peak %.1f %% (%.0f rpm, %.0f N·m)", peak, pw / EN_RPM, pT);
  pl_cmd(p, "splot bte using 1:2:3 with pm3d nocontour notitle, \\\n"
            "  bte using 1:2:3 with lines nosurface lc rgb '#202020' lw 0.7 notitle, \\\n"
            "  bte using 1:2:($3 >= %g ? $3 : NaN) with labels nosurface boxed notitle, \\\n"
            "  envelope using 1:2:(0) with lines nocontour lw 2.5 lc rgb 'black' title 'WOT', \\\n"
            "  envelope using 1:3:(0) with lines nocontour lw 2 dt 2 lc rgb 'black' "
            "title 'closed throttle', \\\n"
            "  peak using 1:2:3 with points nocontour pt 2 ps 1.6 lw 2 lc rgb 'black' title %s",
            lab - 1, pl_quoted(pk, q, sizeof q));
  if (points) {
    char lq[512];
    pl_quoted(o->label ? o->label : "points", lq, sizeof lq);
    if (o->dots)
      pl_cmd(p, ", \\\n  points using 1:2:(0) with points nocontour pt 7 ps 0.25 "
                "lc rgb '#c0392b' title %s", lq);
    else
      pl_cmd(p, ", \\\n  points using 1:2:(0) with points nocontour pt 6 ps 0.6 lw 1 "
                "lc rgb '#c0392b' title %s", lq);
  }
  pl_cmd(p, "\n");
  return 0;
}
