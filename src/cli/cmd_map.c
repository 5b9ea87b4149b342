/* cmd_map.c: `alphasim map build` (gridded fuel map with WOT and closed-throttle curves from
 * measured steady-state points) and `alphasim map plot` (its brake-thermal-efficiency map). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bd_out.h"
#include "cli.h"
#include "config.h"
#include "en_map.h"
#include "pl_gnuplot.h"
#include "pl_map.h"

#define DEF_FUEL "tier2_cert"
#define DEF_SPEED_STEP 100.0  /* rpm */
#define DEF_TORQUE_STEP 5.0   /* N*m */
#define DEF_IDLE 600.0        /* rpm: first grid speed unless a measured line is lower */
#define WARN_REL 0.05         /* a speed line whose fit misses a point by more gets a warning */

static const char map_help[] =
    "usage: alphasim map build POINTS.csv -o MAP.csv --displacement L --cylinders N [options]\n"
    "       alphasim map plot MAP.csv -o OUT.png|svg|pdf [--points POINTS.csv] [options]\n"
    "Engine maps: 'build' fits measured steady-state points and writes the gridded engine data\n"
    "file (doc/vehicle-model.md); 'plot' draws its brake-thermal-efficiency map.\n"
    "'alphasim map build --help' and 'alphasim map plot --help' give the options.\n";

static const char build_help[] =
    "usage: alphasim map build POINTS.csv -o MAP.csv --displacement L --cylinders N [options]\n"
    "Build a gridded fuel map with WOT and closed-throttle (CT) torque curves from an engine's\n"
    "steady-state measured points (doc/engine-maps.md describes the method).\n\n"
    "POINTS.csv: columns speed, torque and fuel with units in the headers (speed[rpm] or\n"
    "speed_rpm, torque[N*m] or torque_Nm, fuel[g/s] or fuel_g_per_s; other columns are\n"
    "ignored), sorted by speed, then torque; each run of equal speeds is a speed line (at least\n"
    "3 lines of at least 4 points; torque and fuel positive).\n\n"
    "  -o, --output FILE        the map (required); written atomically, never over an input\n"
    "      --displacement L     swept volume in litres (required)\n"
    "      --cylinders N        3, 4, 6 or 8: the I3, I4, V6 or V8 friction row of the paper's\n"
    "                           Eq. 2 (required)\n"
    "      --fuel NAME          test fuel, a row of the fuels table (default " DEF_FUEL "): its\n"
    "                           lower heating value checks the points and is recorded\n"
    "      --fuels FILE         the fuels table (default: $ALPHASIM_DATA/fuels.csv, else\n"
    "                           ./data/fuels.csv, else the installed data/fuels.csv)\n"
    "      --speed-step RPM     grid speed step (default 100)\n"
    "      --torque-step NM     grid torque step in N*m (default 5)\n"
    "      --idle-speed RPM     first grid speed (default 600, or the lowest measured speed\n"
    "                           if lower); between it and the lowest line fuel per revolution\n"
    "                           and WOT torque are held\n"
    "      --max-speed RPM      the last grid speed is the first at or above it (default: the\n"
    "                           highest measured speed)\n"
    "      --ct-manifold-pressure KPA\n"
    "                           intake manifold absolute pressure at closed throttle, for the\n"
    "                           CT pumping loss (default 30 kPa; an assumption)\n"
    "      --fit-points K       measured points per fitted coefficient on a speed line\n"
    "                           (default 2; larger smooths more)\n"
    "  -q, --quiet              print nothing but warnings and errors (no 'wrote FILE')\n"
    "  -h, --help               this text\n\n"
    "Prints the fit error of the map at the measured points (RMS and max, absolute and\n"
    "relative), which the map file's comment header also records. Exit status: 0 written, 2\n"
    "an error (FILE:LINE: message; no file is written).\n";

static const char plot_help[] =
    "usage: alphasim map plot MAP.csv -o OUT.png|svg|pdf [--points POINTS.csv] [options]\n"
    "Draw the brake-thermal-efficiency map BTE = T w / (fuel LHV) of an engine map: coloured,\n"
    "with contours every 2 % from 10 % up to the peak (marked), the WOT and closed-throttle\n"
    "curves and, with --points, the measured points.\n\n"
    "  -o, --output FILE        the picture, .png, .svg or .pdf (required); written atomically,\n"
    "                           never over an input\n"
    "  -p, --points FILE        measured points to draw (the 'map build' input format)\n"
    "      --title TEXT         the title (default: the map's file name)\n"
    "      --lhv MJKG           lower heating value in MJ/kg (default: the map's header)\n"
    "      --size WxH           picture size in pixels (default 900x600)\n"
    "  -h, --help               this text\n\n"
    "gnuplot draws the picture (" GNUPLOT_PATH "; $" PL_GNUPLOT_ENV " names another).\n"
    "Exit status: 0 drawn, 2 an error (no file is written).\n";

/* A positive finite number from an option value; -1 with a usage error. */
static int num_arg(const char *cmd, const char *opt, const char *s, double *v) {
  char *end;
  *v = strtod(s, &end);
  if (end == s || *end || !isfinite(*v) || *v <= 0)
    return cli_usage_error(cmd, "%s '%s' is not a positive number", opt, s), -1;
  return 0;
}

/* "WxH" picture size. */
int cli_size_arg(const char *cmd, const char *s, int *w, int *h) {
  char *end;
  long a = strtol(s, &end, 10);
  if (end == s || (*end != 'x' && *end != 'X')) goto bad;
  const char *s2 = end + 1;
  long b = strtol(s2, &end, 10);
  if (end == s2 || *end || a < 100 || b < 100 || a > 10000 || b > 10000) goto bad;
  *w = (int)a;
  *h = (int)b;
  return 0;
bad:
  cli_usage_error(cmd, "--size '%s': give WIDTHxHEIGHT in pixels, 100 to 10000 each", s);
  return -1;
}

/* The file name without its directories. */
static const char *base_name(const char *path) {
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

/* "3571 rpm 205 N*m" for point i */
static const char *point_str(const en_points *p, int i, char *buf, size_t n) {
  snprintf(buf, n, "%.5g rpm %.5g N*m", p->w[i] / EN_RPM, p->T[i]);
  return buf;
}

static int map_build(int argc, char **argv) {
  static const struct option lo[] = {
      {"output", required_argument, NULL, 'o'},       {"displacement", required_argument, NULL, 1},
      {"cylinders", required_argument, NULL, 2},      {"fuel", required_argument, NULL, 3},
      {"fuels", required_argument, NULL, 4},          {"speed-step", required_argument, NULL, 5},
      {"torque-step", required_argument, NULL, 6},    {"idle-speed", required_argument, NULL, 7},
      {"max-speed", required_argument, NULL, 8},      {"ct-manifold-pressure", required_argument, NULL, 9},
      {"fit-points", required_argument, NULL, 10},    {"quiet", no_argument, NULL, 'q'},
      {"help", no_argument, NULL, 'h'},               {NULL, 0, NULL, 0}};
  const char *cmd = "map build", *out = NULL, *fuel_name = DEF_FUEL, *fuels_opt = NULL;
  double disp_L = 0, speed_step = DEF_SPEED_STEP, torque_step = DEF_TORQUE_STEP, idle = 0,
         vmax = 0, p_man_kPa = EN_P_MAN_CT / 1e3, fit_points = EN_FIT_POINTS;
  int cylinders = 0, quiet = 0, c;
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
      case 3: fuel_name = optarg; break;
      case 4: fuels_opt = optarg; break;
      case 5:
        if (num_arg(cmd, "--speed-step", optarg, &speed_step)) return CLI_ERROR;
        break;
      case 6:
        if (num_arg(cmd, "--torque-step", optarg, &torque_step)) return CLI_ERROR;
        break;
      case 7:
        if (num_arg(cmd, "--idle-speed", optarg, &idle)) return CLI_ERROR;
        break;
      case 8:
        if (num_arg(cmd, "--max-speed", optarg, &vmax)) return CLI_ERROR;
        break;
      case 9:
        if (num_arg(cmd, "--ct-manifold-pressure", optarg, &p_man_kPa)) return CLI_ERROR;
        if (p_man_kPa >= EN_P_AMBIENT / 1e3)
          return cli_usage_error(cmd, "--ct-manifold-pressure %g kPa: must be below the ambient "
                                 "%g kPa", p_man_kPa, EN_P_AMBIENT / 1e3);
        break;
      case 10:
        if (num_arg(cmd, "--fit-points", optarg, &fit_points)) return CLI_ERROR;
        if (fit_points < 1)
          return cli_usage_error(cmd, "--fit-points %g: must be at least 1", fit_points);
        break;
      case 'q': quiet = 1; break;
      case 'h': fputs(build_help, stdout); return CLI_OK;
      case ':': return cli_usage_error(cmd, "option '%s' needs a value", argv[optind - 1]);
      default: return cli_usage_error(cmd, "unknown option '%s'", argv[optind - 1]);
    }
  }
  if (optind >= argc) return cli_usage_error(cmd, "missing POINTS.csv");
  const char *points = argv[optind++];
  if (optind < argc) return cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
  if (!out) return cli_usage_error(cmd, "-o MAP.csv is required");
  if (!disp_L)
    return cli_usage_error(cmd, "--displacement L is required (the swept volume in litres, e.g. "
                           "2.487): it sets the closed-throttle torque");
  if (!cylinders)
    return cli_usage_error(cmd, "--cylinders N is required (3, 4, 6 or 8): it selects the "
                           "friction row of the paper's Eq. 2");
  const double vcyl = disp_L / cylinders;
  if (vcyl < 0.1 || vcyl > 2.0)
    return cli_usage_error(cmd, "--displacement %g L over %d cylinders is %.3g L per cylinder; "
                           "Eq. 2 is for light-duty engines (0.1 to 2 L per cylinder)", disp_L,
                           cylinders, vcyl);

  if (quiet) bd_out_set_notice(NULL);
  char fbuf[4096];
  const char *fuels = cli_fuels_path(fuels_opt, fbuf, sizeof fbuf);
  {
    cli_inputs in = {0};
    cli_inputs_add(&in, points);
    cli_inputs_add(&in, fuels);
    const int refused = cli_output_ok(out, &in);
    cli_inputs_free(&in);
    if (refused) return refused;
  }
  bd_err e = {0};
  en_fuel fuel;
  en_points *p = NULL;
  en_model *mod = NULL;
  en_map *map = NULL;
  char *comment = NULL;
  size_t clen = 0;
  FILE *cf = NULL;
  int rc = CLI_ERROR;
  if (en_fuel_find(fuels, fuel_name, &fuel, &e)) {
    rc = cli_error(&e);
    goto out;
  }
  if (!(p = en_points_read(points, fuel.lhv, &e))) {
    rc = cli_error(&e);
    goto out;
  }
  const double w_first = p->w[0], w_last = p->w[p->n - 1];
  if (!idle) idle = fmin(DEF_IDLE, w_first / EN_RPM);
  if (!vmax) vmax = w_last / EN_RPM;
  if (idle * EN_RPM > w_first * (1 + 1e-12)) {
    rc = cli_usage_error(cmd, "--idle-speed %g rpm is above the lowest measured speed (%g rpm): "
                         "the grid must cover the measured points", idle, w_first / EN_RPM);
    goto out;
  }
  if (vmax * EN_RPM < w_last * (1 - 1e-12)) {
    rc = cli_usage_error(cmd, "--max-speed %g rpm is below the highest measured speed (%g rpm): "
                         "the grid must cover the measured points", vmax, w_last / EN_RPM);
    goto out;
  }
  const en_engine g = {disp_L * 1e-3, cylinders, p_man_kPa * 1e3};
  if (!(mod = en_model_fit(p, &g, fit_points, &e))) {
    rc = cli_error(&e);
    goto out;
  }
  for (int j = 0; j < mod->nlines; j++) {
    const en_line *L = &mod->line[j];
    if (L->max_rel > WARN_REL)
      fprintf(stderr, "%s:%d: warning: speed line %g rpm: the fit misses a point by %.1f %% "
              "(RMS %.1f %% over %d points)\n", points, p->row[L->first], L->w / EN_RPM,
              100 * L->max_rel, 100 * L->rms_rel, L->n);
  }
  const en_grid_opts go = {idle * EN_RPM, vmax * EN_RPM, speed_step * EN_RPM, torque_step};
  if (!(map = en_map_grid(mod, &go, &e))) {
    bd_err e2 = {0};
    bd_err_set(&e2, points, 0, "%s", e.msg);
    rc = cli_error(&e2);
    goto out;
  }
  snprintf(map->fuel_name, sizeof map->fuel_name, "%s", fuel.name);
  map->lhv = fuel.lhv;
  en_stats s;
  en_map_stats(map, p, &s);
  if (fabs(s.mean_rel) < 5e-5) s.mean_rel = 0; /* print +0.00, not -0.00 */
  double bw, bT;
  const double bte = en_map_peak_bte(map, fuel.lhv, &bw, &bT);
  const bk_table *t = map->fuel;
  const int ns = t->len[0], nt = t->len[1];
  char pa[64], pr[64];
  point_str(p, s.i_abs, pa, sizeof pa);
  point_str(p, s.i_rel, pr, sizeof pr);

  /* the comment header: source, method, options, curves, fit statistics */
  if (!(cf = open_memstream(&comment, &clen))) goto oom;
  fprintf(cf, "# alphasim engine map: built by 'alphasim map build' from %s (%d points on %d "
          "speed lines, %g-%g rpm)\n", base_name(points), p->n, p->nlines, w_first / EN_RPM,
          w_last / EN_RPM);
  fprintf(cf, "# method: per speed line, weighted least squares of fuel per revolution against "
          "torque (cubic regression spline, %g points per coefficient; quadratic Willans line "
          "for short lines), Steffen spline across speed; tangent then exponential below the "
          "lowest measured torque, tangent above the highest, held below CT (doc/engine-maps.md)\n",
          fit_points);
  fprintf(cf, "# options: --displacement %g --cylinders %d --fuel %s --speed-step %g "
          "--torque-step %g --idle-speed %g --max-speed %g --ct-manifold-pressure %g "
          "--fit-points %g\n", disp_L, cylinders, fuel.name, speed_step, torque_step, idle, vmax,
          p_man_kPa, fit_points);
  fprintf(cf, "# wot: the highest measured torque of each speed line, Steffen spline, held "
          "beyond the measured speeds\n");
  fprintf(cf, "# ct: -(FMEP + PMEP) Vd / (4 pi); FMEP = paper Eq. 2 (%s: %.2f kPa at %.4g L per "
          "cylinder) + 15 kPa (N/1000) + 5 kPa (N/1000)^2 (Barnes-Moss, Heywood 1988); PMEP = "
          "%.3f - %g kPa (assumption)\n", en_arch_name(cylinders),
          en_fmep_eq2(cylinders, g.displacement / cylinders) / 1e3, vcyl,
          EN_P_AMBIENT / 1e3, p_man_kPa);
  fprintf(cf, "# fit at the %d measured points (map minus measured, bilinear on the grid): RMS "
          "%.4f g/s (%.2f %%), max %.4f g/s at %s; max relative %.2f %% at %s; mean relative "
          "%+.2f %%\n", s.n, s.rms_abs * 1e3, 100 * s.rms_rel, s.max_abs * 1e3, pa,
          100 * s.max_rel, pr, 100 * s.mean_rel);
  fprintf(cf, "# grid: %d speeds (%g-%g rpm) x %d torques (%g to %g N*m); peak brake thermal "
          "efficiency %.1f %% at %g rpm %g N*m (LHV %.2f MJ/kg)\n", ns, t->bp[0][0] / EN_RPM,
          t->bp[0][ns - 1] / EN_RPM, nt, t->bp[1][0], t->bp[1][nt - 1], 100 * bte, bw / EN_RPM,
          bT, fuel.lhv / 1e6);
  if (fclose(cf) != 0) {
    cf = NULL;
    goto oom;
  }
  cf = NULL;
  if (en_map_write(map, comment, out, &e)) {
    rc = cli_error(&e);
    goto out;
  }
  if (!quiet) {
    FILE *info = cli_info(out);
    fprintf(info, "%s: %d points on %d speed lines (%g-%g rpm); fuel %s, LHV %.2f MJ/kg\n",
            points, p->n, p->nlines, w_first / EN_RPM, w_last / EN_RPM, fuel.name,
            fuel.lhv / 1e6);
    fprintf(info, "fit at the measured points: RMS %.4f g/s (%.2f %%), max %.4f g/s at %s; "
            "max relative %.2f %% at %s\n", s.rms_abs * 1e3, 100 * s.rms_rel, s.max_abs * 1e3,
            pa, 100 * s.max_rel, pr);
    fprintf(info, "closed throttle %.1f N*m at %g rpm to %.1f N*m at %g rpm; peak BTE %.1f %% at "
            "%g rpm %g N*m\n", map->ct[0], t->bp[0][0] / EN_RPM, map->ct[ns - 1],
            t->bp[0][ns - 1] / EN_RPM, 100 * bte, bw / EN_RPM, bT);
    fprintf(info, "map %s: %d speeds x %d torques\n", out, ns, nt);
  }
  rc = CLI_OK;
  goto out;
oom:
  fprintf(stderr, "alphasim map build: out of memory\n");
out:
  if (cf) fclose(cf);
  free(comment);
  en_map_free(map);
  en_model_free(mod);
  en_points_free(p);
  return rc;
}

static int map_plot(int argc, char **argv) {
  static const struct option lo[] = {
      {"output", required_argument, NULL, 'o'}, {"points", required_argument, NULL, 'p'},
      {"title", required_argument, NULL, 1},    {"lhv", required_argument, NULL, 2},
      {"size", required_argument, NULL, 3},     {"help", no_argument, NULL, 'h'},
      {NULL, 0, NULL, 0}};
  const char *cmd = "map plot", *out = NULL, *points = NULL, *title = NULL;
  double lhv = 0;
  int width = 900, height = 600, c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":o:p:h", lo, NULL)) != -1) {
    switch (c) {
      case 'o': out = optarg; break;
      case 'p': points = optarg; break;
      case 1: title = optarg; break;
      case 2:
        if (num_arg(cmd, "--lhv", optarg, &lhv)) return CLI_ERROR;
        lhv *= 1e6;
        break;
      case 3:
        if (cli_size_arg(cmd, optarg, &width, &height)) return CLI_ERROR;
        break;
      case 'h': fputs(plot_help, stdout); return CLI_OK;
      case ':': return cli_usage_error(cmd, "option '%s' needs a value", argv[optind - 1]);
      default: return cli_usage_error(cmd, "unknown option '%s'", argv[optind - 1]);
    }
  }
  if (optind >= argc) return cli_usage_error(cmd, "missing MAP.csv");
  const char *mapfile = argv[optind++];
  if (optind < argc) return cli_usage_error(cmd, "unexpected argument '%s'", argv[optind]);
  if (!out) return cli_usage_error(cmd, "-o OUT.png|svg|pdf is required");
  {
    cli_inputs in = {0};
    cli_inputs_add(&in, mapfile);
    cli_inputs_add(&in, points);
    const int refused = cli_output_ok(out, &in);
    cli_inputs_free(&in);
    if (refused) return refused;
  }
  bd_err e = {0};
  char gp[4096];
  if (pl_gnuplot_find(out, gp, sizeof gp, &e)) return cli_error(&e); /* before reading */
  en_map *m = NULL;
  en_points *p = NULL;
  pl_plot *pl = NULL;
  int rc = CLI_ERROR;
  if (!(m = en_map_read(mapfile, &e)) || (points && !(p = en_points_read(points, 0, &e)))) {
    rc = cli_error(&e);
    goto out;
  }
  if (!lhv) lhv = m->lhv;
  if (!(lhv > 0)) {
    bd_err_set(&e, mapfile, 0, "the map's header gives no lhv_MJ_per_kg; give --lhv MJ/kg");
    rc = cli_error(&e);
    goto out;
  }
  char tbuf[512];
  if (!title) {
    snprintf(tbuf, sizeof tbuf, "%s: brake thermal efficiency", base_name(mapfile));
    title = tbuf;
  }
  if (!(pl = pl_open(out, width, height, &e))) {
    rc = cli_error(&e);
    goto out;
  }
  const pl_map_opts o = {.title = title,
                         .lhv = lhv,
                         .w = p ? p->w : NULL,
                         .T = p ? p->T : NULL,
                         .n = p ? p->n : 0,
                         .label = "measured points"};
  if (pl_map(pl, m, &o, &e) || pl_run(pl, &e)) {
    rc = cli_error(&e);
    goto out;
  }
  rc = CLI_OK;
out:
  pl_close(pl);
  en_points_free(p);
  en_map_free(m);
  return rc;
}

int cmd_map(int argc, char **argv) {
  static const cli_sub subs[] = {
      {"build", map_build},
      {"plot", map_plot},
      {NULL, NULL}};
  return cli_subcommand("map", map_help, subs, argc, argv);
}
