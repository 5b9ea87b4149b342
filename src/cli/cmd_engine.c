/* cmd_engine.c: `alphasim engine scale` (an engine map resized to another displacement, the
 * paper's engine scaling) and `alphasim engine compare` (BSFC difference of two maps). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bd_out.h"
#include "cli.h"
#include "config.h"
#include "en_scale.h"
#include "pl_diff.h"
#include "pl_gnuplot.h"

#define DIFF_NW 120 /* BSFC-difference samples across speed */
#define DIFF_NT 120 /* and across torque */

static const char engine_help[] =
    "usage: alphasim engine scale MAP.csv --displacement L [--cylinders N] -o OUT.csv [options]\n"
    "       alphasim engine compare A.csv B.csv [-o OUT.png|svg|pdf] [options]\n"
    "Engine maps resized to another displacement by the paper's engine scaling ('scale'), and\n"
    "the BSFC difference of two maps ('compare'); doc/engine-scaling.md.\n"
    "'alphasim engine scale --help' and 'alphasim engine compare --help' give the options.\n";

static const char scale_help[] =
    "usage: alphasim engine scale MAP.csv --displacement L [--cylinders N] -o OUT.csv [options]\n"
    "Scale an engine map (doc/vehicle-model.md; its header must give displacement_L= and\n"
    "cylinders=, as 'alphasim map build' writes them) to another displacement, as the paper's\n"
    "'Engine Scaling' section does (doc/engine-scaling.md):\n"
    "  1. proportional resizing at constant bore/stroke: torques (the map's torque axis, WOT\n"
    "     and CT) and fuel flow times the displacement ratio k; speeds unchanged;\n"
    "  2. heat transfer (Eq. 1): fuel x (1 + (x^(-1/11.5) - 1) 1250 rpm / N), x the cylinder\n"
    "     volume ratio;\n"
    "  3. friction (Eq. 2): the FMEP change of the new cylinder volume and architecture as a\n"
    "     torque shift of the torque axis, WOT and CT;\n"
    "  4. knock (Eq. 4-7), only when the cylinder volume grows: fuel x max(1, b1 + b2 tau +\n"
    "     b3 N + b4 tau N), regressed (GSL) on the source points with fratio > 1 (Eq. 5).\n"
    "The result is a map in the same format on the source's speeds and multiples of the torque\n"
    "step; its header says how it was derived.\n\n"
    "  -o, --output FILE        the scaled map (required); written atomically, never over an\n"
    "                           input\n"
    "      --displacement L     target swept volume in litres (required; 0.1 to 2 L per\n"
    "                           cylinder, the cylinder volume changed by a factor 1/4 to 4)\n"
    "      --cylinders N        target cylinder count, 3, 4, 6 or 8 (the I3, I4, V6 and V8 rows\n"
    "                           of Eq. 2; default: the source's)\n"
    "      --torque-step NM     torque step of the written grid (default: the source's)\n"
    "      --no-heat            leave out the heat-transfer adjustment (Eq. 1)\n"
    "      --no-friction        leave out the friction adjustment (Eq. 2)\n"
    "      --no-knock           leave out the knock adjustment (Eq. 4-7)\n"
    "      --plot FILE          also draw the BSFC change of the adjustments against the\n"
    "                           proportionally resized map, in %, over speed and torque (like\n"
    "                           the paper's Figure 11), .png, .svg or .pdf, with gnuplot\n"
    "      --size WxH           picture size in pixels (default 900x600)\n"
    "  -q, --quiet              print nothing but warnings and errors\n"
    "  -h, --help               this text\n\n"
    "Exit status: 0 written, 2 an error (FILE: message; nothing is written).\n";

static const char compare_help[] =
    "usage: alphasim engine compare A.csv B.csv [-o OUT.png|svg|pdf] [options]\n"
    "The BSFC difference of map A against map B, fuel_A / fuel_B - 1 at equal speed and brake\n"
    "torque, over the speeds both cover and the torques from 0 to the lower of the two WOT\n"
    "curves (120 x 120 samples): mean, RMS, smallest and largest, printed; with -o drawn as a\n"
    "contour map with both WOT curves. E.g. a scaled map against a measured map of an engine\n"
    "of that size (the paper's Table 5 and Figure 10).\n\n"
    "  -o, --output FILE        the picture, .png, .svg or .pdf; written atomically, never over an\n"
    "                           input\n"
    "      --title TEXT         the title (default: the two file names)\n"
    "      --size WxH           picture size in pixels (default 900x600)\n"
    "  -h, --help               this text\n\n"
    "Exit status: 0 done, 2 an error.\n";

/* The file name without its directories. */
static const char *base_name(const char *path) {
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

/* The highest WOT torque of m and its speed. */
static double wot_peak(const en_map *m, double *w) {
  double best = -INFINITY;
  for (int i = 0; i < m->fuel->len[0]; i++)
    if (m->wot[i] > best) {
      best = m->wot[i];
      *w = m->fuel->bp[0][i];
    }
  return best;
}

/* The comment header of a scaled map: source, factors, equations, curves. */
static char *scale_comment(const char *srcname, const en_map *src, const en_map *m,
                           const en_scale_info *in, unsigned steps) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) return NULL;
  const bk_table *t = m->fuel;
  const int ns = t->len[0], nt = t->len[1];
  fprintf(f, "# alphasim engine map: scaled by 'alphasim engine scale' from %s (%.4g L %s) to "
          "%.4g L %s (doc/engine-scaling.md)\n", base_name(srcname), src->displacement * 1e3,
          en_arch_name(src->cylinders), m->displacement * 1e3, en_arch_name(m->cylinders));
  fprintf(f, "# proportional resizing at constant bore/stroke: displacement ratio k = %.6g "
          "(torque axis, WOT, CT and fuel x k; speeds unchanged), cylinder volume ratio x = %.6g "
          "(%.4g to %.4g L)\n", in->k, in->x, src->displacement * 1e3 / src->cylinders,
          m->displacement * 1e3 / m->cylinders);
  if (steps & EN_SCALE_HEAT)
    fprintf(f, "# heat transfer (paper Eq. 1): fuel x (1 + (x^(-1/11.5) - 1) 1250/N): %.5f at "
            "%g rpm to %.5f at %g rpm\n", in->ht_lo, t->bp[0][0] / EN_RPM, in->ht_hi,
            t->bp[0][ns - 1] / EN_RPM);
  else
    fprintf(f, "# heat transfer (paper Eq. 1): left out (--no-heat)\n");
  if (steps & EN_SCALE_FRICTION)
    fprintf(f, "# friction (paper Eq. 2): FMEP %s %.2f kPa -> %s %.2f kPa; torque axis, WOT and "
            "CT shifted by %+.4g N*m\n", en_arch_name(src->cylinders), in->fmep0 / 1e3,
            en_arch_name(m->cylinders), in->fmep1 / 1e3, in->dT_fric);
  else
    fprintf(f, "# friction (paper Eq. 2): left out (--no-friction)\n");
  if (in->knock_done)
    fprintf(f, "# knock (paper Eq. 4-7): %d source points with fratio > 1; fuel x max(1, %.6g "
            "%+.6g tau %+.6g N %+.6g tau N) (tau = (T - CT)/k, N*m of the source engine; N rpm); "
            "largest %.4f at %g rpm %g N*m\n", in->knock_n, in->b[0], in->b[1], in->b[2],
            in->b[3], in->knock_max, in->knock_w / EN_RPM, in->knock_T);
  else
    fprintf(f, "# knock (paper Eq. 4-7): not applied: %s (%d points with fratio > 1)\n",
            in->knock_why ? in->knock_why : "?", in->knock_n);
  double ww = 0, bw = 0, bT = 0;
  const double wp = wot_peak(m, &ww), bte = en_map_peak_bte(m, m->lhv, &bw, &bT);
  fprintf(f, "# wot: highest %.4g N*m at %g rpm; grid: %d speeds (%g-%g rpm) x %d torques (%g "
          "to %g N*m)", wp, ww / EN_RPM, ns, t->bp[0][0] / EN_RPM, t->bp[0][ns - 1] / EN_RPM,
          nt, t->bp[1][0], t->bp[1][nt - 1]);
  if (bte > 0)
    fprintf(f, "; peak brake thermal efficiency %.1f %% at %g rpm %g N*m", 100 * bte,
            bw / EN_RPM, bT);
  fputc('\n', f);
  if (fclose(f) != 0) {
    free(buf);
    return NULL;
  }
  return buf;
}

/* A positive finite number from an option value; -1 with a usage error. */
static int num_arg(const char *cmd, const char *opt, const char *s, double *v) {
  char *end;
  *v = strtod(s, &end);
  if (end == s || *end || !isfinite(*v) || *v <= 0)
    return cli_usage_error(cmd, "%s '%s' is not a positive number", opt, s), -1;
  return 0;
}

/* Draw d into out (gp: the gnuplot found before). */
static int draw_diff(const char *out, const en_diff *d, const pl_diff_opts *o, int width,
                     int height, bd_err *e) {
  pl_plot *pl = pl_open(out, width, height, e);
  if (!pl) return -1;
  const int rc = pl_diff(pl, d, o, e) || pl_run(pl, e) ? -1 : 0;
  pl_close(pl);
  return rc;
}

/* The file writing path would reach, as "REALDIR/NAME" (symlinks followed; the file need not
 * exist); NULL when its directory does not exist. malloc'd. */
static char *out_name(const char *path) {
  char *t = bd_out_target(path), *r = NULL;
  if (!t) return NULL;
  char *slash = strrchr(t, '/');
  const char *dir = slash ? (slash == t ? "/" : t) : ".", *name = slash ? slash + 1 : t;
  if (slash && slash != t) *slash = '\0';
  char *d = realpath(dir, NULL);
  if (d && asprintf(&r, "%s/%s", d, name) < 0) r = NULL;
  free(d);
  free(t);
  return r;
}

/* Nonzero when writing a and b would write one file (or both are standard output). */
static int same_file(const char *a, const char *b) {
  if (bd_out_is_stdout(a) || bd_out_is_stdout(b)) return bd_out_is_stdout(a) && bd_out_is_stdout(b);
  char *x = out_name(a), *y = out_name(b);
  const int same = x && y && !strcmp(x, y);
  free(x);
  free(y);
  return same;
}

static int engine_scale(int argc, char **argv) {
  static const struct option lo[] = {
      {"output", required_argument, NULL, 'o'},   {"displacement", required_argument, NULL, 1},
      {"cylinders", required_argument, NULL, 2},  {"torque-step", required_argument, NULL, 3},
      {"no-heat", no_argument, NULL, 4},          {"no-friction", no_argument, NULL, 5},
      {"no-knock", no_argument, NULL, 6},         {"plot", required_argument, NULL, 7},
      {"size", required_argument, NULL, 8},       {"quiet", no_argument, NULL, 'q'},
      {"help", no_argument, NULL, 'h'},           {NULL, 0, NULL, 0}};
  const char *cmd = "engine scale", *out = NULL, *plot = NULL;
  double disp_L = 0, dT = 0;
  int cylinders = 0, quiet = 0, width = 900, height = 600, c;
  unsigned steps = EN_SCALE_ALL;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":o:qh", lo, NULL)) != -1) {
    switch (c) {
      case 'o': out = optarg; break;
      case 1:
        if (num_arg(cmd, "--displacement", optarg, &disp_L)) return CLI_ERROR;
        break;
      case 2: {
        char *end;
        long n = strtol(optarg, &end, 10);
        if (end == optarg || *end || !en_arch_known((int)n))
          return cli_usage_error(cmd, "--cylinders '%s': the paper's Eq. 2 gives friction for 3 "
                                 "(I3), 4 (I4), 6 (V6) and 8 (V8) cylinders only", optarg);
        cylinders = (int)n;
        break;
      }
      case 3:
        if (num_arg(cmd, "--torque-step", optarg, &dT)) return CLI_ERROR;
        break;
      case 4: steps &= ~EN_SCALE_HEAT; break;
      case 5: steps &= ~EN_SCALE_FRICTION; break;
      case 6: steps &= ~EN_SCALE_KNOCK; break;
      case 7: plot = optarg; break;
      case 8:
        if (cli_size_arg(cmd, optarg, &width, &height)) return CLI_ERROR;
        break;
      case 'q': quiet = 1; break;
      case 'h': fputs(scale_help, stdout); return CLI_OK;
      case ':': return cli_usage_error(cmd, "option '%s' needs a value", argv[optind - 1]);
      default: return cli_usage_error(cmd, "unknown option '%s'", argv[optind - 1]);
    }
  }
  if (optind >= argc) return cli_usage_error(cmd, "missing MAP.csv");
  const char *src = argv[optind++];
  if (optind < argc) return cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
  if (!out) return cli_usage_error(cmd, "-o OUT.csv is required");
  if (!disp_L)
    return cli_usage_error(cmd, "--displacement L is required (the target swept volume in "
                           "litres, e.g. 1.5)");
  if (plot && same_file(out, plot))
    return cli_usage_error(cmd, "-o and --plot name the same file '%s'", plot);
  {
    cli_inputs in = {0};
    cli_inputs_add(&in, src);
    int refused = cli_output_ok(out, &in);
    if (!refused && plot) {
      cli_inputs_add(&in, out); /* the picture must not replace the map either */
      refused = cli_output_ok(plot, &in);
    }
    cli_inputs_free(&in);
    if (refused) return refused;
  }
  if (quiet) bd_out_set_notice(NULL);
  bd_err e = {0};
  char gp[4096];
  if (plot && pl_gnuplot_find(plot, gp, sizeof gp, &e)) return cli_error(&e); /* before work */
  en_map *m = NULL, *scaled = NULL, *prop = NULL;
  en_diff *d = NULL;
  char *comment = NULL;
  int rc = CLI_ERROR;
  if (!(m = en_map_read(src, &e))) {
    rc = cli_error(&e);
    goto out;
  }
  const en_scale_opts o = {disp_L * 1e-3, cylinders ? cylinders : m->cylinders, steps, dT};
  en_scale_info info;
  if (!(scaled = en_map_scale(m, src, &o, &info, &e))) {
    rc = cli_error(&e);
    goto out;
  }
  if (plot) {
    const en_scale_opts po = {o.displacement, o.cylinders, 0, dT};
    if (!(prop = en_map_scale(m, src, &po, NULL, &e))) {
      rc = cli_error(&e);
      goto out;
    }
    bd_err ed = {0};
    if (!(d = en_diff_alloc(scaled, prop, DIFF_NW, DIFF_NT, &ed))) {
      bd_err_set(&e, src, 0, "the BSFC change picture: %s", ed.msg);
      rc = cli_error(&e);
      goto out;
    }
    char title[512], la[160], lb[160];
    snprintf(title, sizeof title, "%s to %.4g L %s: BSFC, adjusted / proportionally resized",
             base_name(src), disp_L, en_arch_name(o.cylinders));
    snprintf(la, sizeof la, "WOT, scaled");
    snprintf(lb, sizeof lb, "WOT, proportionally resized");
    const pl_diff_opts dopt = {title, la, lb};
    if (draw_diff(plot, d, &dopt, width, height, &e)) {
      rc = cli_error(&e);
      goto out;
    }
  }
  if (!(comment = scale_comment(src, m, scaled, &info, steps))) {
    fprintf(stderr, "alphasim engine scale: out of memory\n");
    goto out;
  }
  if (en_map_write(scaled, comment, out, &e)) {
    rc = cli_error(&e);
    goto out;
  }
  if (!(steps & EN_SCALE_KNOCK) || info.knock_done || !(info.x > 1)) {
    /* nothing to warn about */
  } else {
    fprintf(stderr, "%s: warning: knock adjustment not applied: %s\n", src, info.knock_why);
  }
  if (!quiet) {
    FILE *f = cli_info(out);
    double ww = 0;
    const double wp = wot_peak(scaled, &ww);
    fprintf(f, "%s: %.4g L %s scaled to %.4g L %s: k = %.4f, cylinder volume ratio x = %.4f\n",
            src, m->displacement * 1e3, en_arch_name(m->cylinders), disp_L,
            en_arch_name(o.cylinders), info.k, info.x);
    fprintf(f, "heat transfer (Eq. 1): fuel x %.4f to %.4f; friction (Eq. 2): FMEP %.2f -> %.2f "
            "kPa, torque %+.3f N*m\n", info.ht_lo, info.ht_hi, info.fmep0 / 1e3,
            info.fmep1 / 1e3, info.dT_fric);
    if (info.knock_done)
      fprintf(f, "knock (Eq. 4-7): %d points with fratio > 1, fuel x up to %.4f at %g rpm %g "
              "N*m\n", info.knock_n, info.knock_max, info.knock_w / EN_RPM, info.knock_T);
    else
      fprintf(f, "knock (Eq. 4-7): not applied: %s\n", info.knock_why);
    fprintf(f, "highest WOT torque %.1f N*m at %g rpm\n", wp, ww / EN_RPM);
    if (d)
      fprintf(f, "BSFC change against proportional resizing: mean %+.2f %%, from %+.2f %% at %g "
              "rpm %.0f N*m to %+.2f %% at %g rpm %.0f N*m\n", 100 * d->mean, 100 * d->min,
              d->w_min / EN_RPM, d->T_min, 100 * d->max, d->w_max / EN_RPM, d->T_max);
  }
  rc = CLI_OK;
out:
  free(comment);
  en_diff_free(d);
  en_map_free(prop);
  en_map_free(scaled);
  en_map_free(m);
  return rc;
}

static int engine_compare(int argc, char **argv) {
  static const struct option lo[] = {
      {"output", required_argument, NULL, 'o'}, {"title", required_argument, NULL, 1},
      {"size", required_argument, NULL, 2},     {"help", no_argument, NULL, 'h'},
      {NULL, 0, NULL, 0}};
  const char *cmd = "engine compare", *out = NULL, *title = NULL;
  int width = 900, height = 600, c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":o:h", lo, NULL)) != -1) {
    switch (c) {
      case 'o': out = optarg; break;
      case 1: title = optarg; break;
      case 2:
        if (cli_size_arg(cmd, optarg, &width, &height)) return CLI_ERROR;
        break;
      case 'h': fputs(compare_help, stdout); return CLI_OK;
      case ':': return cli_usage_error(cmd, "option '%s' needs a value", argv[optind - 1]);
      default: return cli_usage_error(cmd, "unknown option '%s'", argv[optind - 1]);
    }
  }
  if (argc - optind != 2) return cli_usage_error(cmd, "give two maps, A.csv and B.csv");
  const char *fa = argv[optind], *fb = argv[optind + 1];
  if (out) {
    cli_inputs in = {0};
    cli_inputs_add(&in, fa);
    cli_inputs_add(&in, fb);
    const int refused = cli_output_ok(out, &in);
    cli_inputs_free(&in);
    if (refused) return refused;
  }
  bd_err e = {0};
  char gp[4096];
  if (out && pl_gnuplot_find(out, gp, sizeof gp, &e)) return cli_error(&e);
  en_map *a = NULL, *b = NULL;
  en_diff *d = NULL;
  int rc = CLI_ERROR;
  if (!(a = en_map_read(fa, &e)) || !(b = en_map_read(fb, &e))) {
    rc = cli_error(&e);
    goto out;
  }
  if (!(d = en_diff_alloc(a, b, DIFF_NW, DIFF_NT, &e))) {
    bd_err e2 = {0};
    bd_err_set(&e2, fa, 0, "against %s: %s", fb, e.msg);
    rc = cli_error(&e2);
    goto out;
  }
  if (out) {
    char tbuf[512];
    if (!title) {
      snprintf(tbuf, sizeof tbuf, "BSFC of %s against %s", base_name(fa), base_name(fb));
      title = tbuf;
    }
    char la[300], lb[300];
    snprintf(la, sizeof la, "WOT, %s", base_name(fa));
    snprintf(lb, sizeof lb, "WOT, %s", base_name(fb));
    const pl_diff_opts o = {title, la, lb};
    if (draw_diff(out, d, &o, width, height, &e)) {
      rc = cli_error(&e);
      goto out;
    }
  }
  FILE *f = out ? cli_info(out) : stdout;
  fprintf(f, "BSFC of %s against %s at equal speed and torque, %d points below both WOT curves "
          "(%g-%g rpm, 0-%g N*m):\n", fa, fb, d->n, d->w[0] / EN_RPM, d->w[d->nw - 1] / EN_RPM,
          d->T[d->nt - 1]);
  fprintf(f, "mean %+.2f %%, RMS %.2f %%, min %+.2f %% at %.0f rpm %.0f N*m, max %+.2f %% at %.0f "
          "rpm %.0f N*m\n", 100 * d->mean, 100 * d->rms, 100 * d->min, d->w_min / EN_RPM,
          d->T_min, 100 * d->max, d->w_max / EN_RPM, d->T_max);
  rc = CLI_OK;
out:
  en_diff_free(d);
  en_map_free(b);
  en_map_free(a);
  return rc;
}

int cmd_engine(int argc, char **argv) {
  static const cli_sub subs[] = {
      {"scale", engine_scale},
      {"compare", engine_compare},
      {NULL, NULL}};
  return cli_subcommand("engine", engine_help, subs, argc, argv);
}
