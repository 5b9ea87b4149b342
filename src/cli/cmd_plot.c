/* cmd_plot.c: `alphasim plot`: pictures of a vehicle run's CSV log (speed trace, gear and
 * lockup, cumulative fuel, engine operating points over the efficiency map) with gnuplot. */
#include <assert.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bd_csv.h"
#include "cli.h"
#include "config.h"
#include "en_map.h"
#include "pl_gnuplot.h"
#include "pl_map.h"

#define MAX_DOTS 20000 /* operating points drawn at most (evenly decimated beyond) */

static const char plot_help[] =
    "usage: alphasim plot RESULT.csv -o OUT.png|svg|pdf [--kind KIND] [options]\n"
    "Draw a vehicle run's log (the CSV of 'alphasim run': time[s] first, units in the headers).\n\n"
    "  -o, --output FILE        the picture, .png, .svg or .pdf (required); written atomically,\n"
    "                           never over an input\n"
    "  -k, --kind KIND          speed      vehicle and target speed over time, and the speed\n"
    "                                      error against the +-2 mph tolerance (default)\n"
    "                           gear       gear and converter lockup over time (lockup if\n"
    "                                      the log has it)\n"
    "                           fuel       cumulative fuel over time\n"
    "                           operating  engine operating points over the brake-thermal-\n"
    "                                      efficiency map (needs --map)\n"
    "  -m, --map MAP.csv        engine map for --kind operating ('alphasim map build')\n"
    "  -c, --columns NAME=COL[,NAME=COL...]\n"
    "                           take signal NAME from column COL (a bare name or a full\n"
    "                           header); may be repeated\n"
    "      --speed-unit UNIT    speed axis unit (default: that of the speed column)\n"
    "      --lhv MJKG           lower heating value for --kind operating (default: the map's)\n"
    "      --title TEXT         the title (default: the file name and what is drawn)\n"
    "      --marks T[:LABEL],...  dashed vertical lines at these times (s), labelled: the\n"
    "                           phases of a test ('0:bag 1,505:bag 2')\n"
    "      --size WxH           picture size in pixels (default 900x600)\n"
    "  -h, --help               this text\n\n"
    "Signals and their default columns (the contract with the vehicle diagrams; units come\n"
    "from the headers and are converted): time (time[s]), target and speed (vehicle speed,\n"
    "e.g. speed[mph]), gear, lockup (0/1), fuel_cum (cumulative fuel mass, e.g. fuel_cum[g]),\n"
    "engine_speed (e.g. engine_speed[rpm]) and engine_torque (e.g. engine_torque[N*m]).\n\n"
    "gnuplot draws the picture (" GNUPLOT_PATH "; $" PL_GNUPLOT_ENV " names another).\n"
    "Exit status: 0 drawn, 2 an error (no file is written).\n";

enum { S_TIME, S_TARGET, S_SPEED, S_GEAR, S_LOCKUP, S_FUEL, S_ENGW, S_ENGT, S_N };

/* The signals a run log provides: name (the default column), dimension (L M T), an example. */
static const struct {
  const char *name;
  signed char dim[3];
  const char *what;
  const char *example;
} sig[S_N] = {
    {"time", {0, 0, 1}, "a time", "time[s]"},
    {"target", {1, 0, -1}, "a speed", "target[mph]"},
    {"speed", {1, 0, -1}, "a speed", "speed[mph]"},
    {"gear", {0, 0, 0}, "a number", "gear[-]"},
    {"lockup", {0, 0, 0}, "a number (0 or 1)", "lockup[-]"},
    {"fuel_cum", {0, 1, 0}, "a mass", "fuel_cum[g]"},
    {"engine_speed", {0, 0, -1}, "an angular speed", "engine_speed[rpm]"},
    {"engine_torque", {2, 1, -2}, "a torque", "engine_torque[N*m]"},
};

typedef enum { K_SPEED, K_GEAR, K_FUEL, K_OPERATING } plot_kind;
static const char *kind_names[] = {"speed", "gear", "fuel", "operating"};

/* The unit text of column col's header ("mph" of "speed[mph]" or "speed_mph"), or si. */
static void unit_label(const bd_csv *c, int col, const char *si, char *buf, size_t n) {
  const char *h = c->header[col];
  const char *br = strchr(h, '[');
  if (!c->has_unit[col]) {
    snprintf(buf, n, "%s", si);
  } else if (br) {
    snprintf(buf, n, "%.*s", (int)(strlen(br) - 2), br + 1);
  } else {
    size_t k = 0;
    for (const char *s = h + strlen(c->name[col]) + 1; *s && k + 2 < n; s++) {
      if (!strncmp(s, "_per_", 5)) {
        buf[k++] = '/';
        s += 4;
      } else {
        buf[k++] = *s == '_' ? '*' : *s;
      }
    }
    buf[k] = '\0';
  }
}

/* Resolve signal s to a column of c (override cols[s] or its default name), check it is all
 * numbers of the right dimension. -1 with a message (missing: only when required). */
static int signal_col(const bd_csv *c, int s, const char *const *cols, const char *kind,
                      int required, bd_err *e) {
  const char *name = cols[s] ? cols[s] : sig[s].name;
  int col = bd_csv_find(c, name);
  if (col < 0) {
    if (!required) return -1;
    char list[BD_CSV_LIST_MAX + 8];
    bd_csv_columns_str(c, list, sizeof list);
    bd_err_set(e, c->file, c->header_line, "no column '%s' for the %s signal of --kind %s "
               "(columns: %s); name one with --columns %s=COLUMN", name, sig[s].name, kind, list,
               sig[s].name);
    return -2;
  }
  if (bd_csv_check_numeric(c, col, e)) return -2;
  const bd_unit *u = &c->unit[col];
  if (u->dim[0] != sig[s].dim[0] || u->dim[1] != sig[s].dim[1] || u->dim[2] != sig[s].dim[2] ||
      u->dim[3] || u->dim[4]) {
    bd_err_set(e, c->file, c->header_line, "column '%s' (the %s signal) is not %s%s (write e.g. "
               "%s)", c->header[col], sig[s].name, sig[s].what,
               c->has_unit[col] ? "" : ": it has no unit", sig[s].example);
    return -2;
  }
  return col;
}

/* --marks T[:LABEL],...: each T a number of seconds, each LABEL without quotes. */
static int check_marks(const char *s) {
  while (*s) {
    char *end;
    const double t = strtod(s, &end);
    if (end == s || !isfinite(t))
      return cli_usage_error("plot", "--marks: '%s' does not start with a time in seconds", s);
    s = end;
    if (*s == ':') {
      const size_t l = strcspn(s + 1, ",");
      if (memchr(s + 1, '\'', l) || memchr(s + 1, '"', l) || memchr(s + 1, '\\', l))
        return cli_usage_error("plot", "--marks: a label may not hold quotes or backslashes");
      s += 1 + l;
    }
    if (*s == ',') s++;
    else if (*s) return cli_usage_error("plot", "--marks: expected ',' at '%s'", s);
  }
  return 0;
}

/* The marks as dashed vertical lines, labelled at the top (labels only when labels). */
static void draw_marks(pl_plot *p, const char *s, int labels) {
  int i = 0;
  while (s && *s) {
    char *end;
    const double t = strtod(s, &end);
    s = end;
    i++;
    pl_cmd(p, "set arrow %d from %.9g, graph 0 to %.9g, graph 1 nohead dt 2 lw 1 lc rgb "
              "'#707070' front\n", i, t, t);
    if (*s == ':') {
      const int l = (int)strcspn(s + 1, ",");
      if (labels)
        pl_cmd(p, "set label %d '%.*s' at %.9g, graph 0.96 offset 0.4,0 left tc rgb '#505050' "
                  "front\n", i, l, s + 1, t);
      s += 1 + l;
    }
    if (*s == ',') s++;
  }
}

/* Parse "NAME=COL[,NAME=COL...]" into cols (pointers into the copy *keep). */
static int parse_columns(const char *arg, char **keep, const char **cols) {
  char *s = strdup(arg);
  if (!s) return cli_usage_error("plot", "out of memory");
  *keep = s;
  for (char *sv = NULL, *tok = strtok_r(s, ",", &sv); tok; tok = strtok_r(NULL, ",", &sv)) {
    char *eq = strchr(tok, '=');
    if (!eq || eq == tok || !eq[1])
      return cli_usage_error("plot", "--columns '%s': give NAME=COLUMN", tok);
    *eq = '\0';
    int k = 0;
    while (k < S_N && strcmp(sig[k].name, tok)) k++;
    if (k == S_N)
      return cli_usage_error("plot", "--columns: unknown signal '%s' (time, target, speed, gear, "
                             "lockup, fuel_cum, engine_speed, engine_torque)", tok);
    cols[k] = eq + 1;
  }
  return 0;
}

/* Rows handed to gnuplot for a line at most (a 0.01 s log of an FTP has 137,401; gnuplot's
 * filled steps draw nothing with that many, and a picture has about a thousand pixels). */
#define MAX_ROWS 6000

/* How series() writes the rows: lines, evenly decimated to MAX_ROWS; or steps, the rows where
 * a value changes (exact for piecewise-constant signals such as gear and lockup), column 1
 * held at its last nonzero value while 0 (a gear through a shift). */
typedef enum { SER_LINES, SER_STEPS } ser_mode;

/* Write the time series of columns col[0..n-1] (col[0] time), each converted from SI with
 * unit[k] (NULL: SI), from t = 0 on when the log runs past it (a run's pre-roll belongs to no
 * phase). */
static int series(pl_plot *p, const bd_csv *c, const int *col, const bd_unit *const *unit, int n,
                  ser_mode mode, char *path, size_t pn, bd_err *e) {
  FILE *f = pl_data(p, "series.dat", path, pn, e);
  if (!f) return -1;
  int r0 = 0;
  if (c->nrows > 0 && bd_csv_at(c, c->nrows - 1, col[0]) > 0)
    while (r0 < c->nrows - 1 && bd_csv_at(c, r0, col[0]) < 0) r0++;
  const int rows = c->nrows - r0;
  const int stride = mode == SER_LINES && rows > MAX_ROWS ? (rows + MAX_ROWS - 1) / MAX_ROWS : 1;
  double prev[8] = {0}, held = 0;
  assert(n <= 8);
  for (int r = r0; r < c->nrows; r++) {
    double v[8];
    for (int k = 0; k < n; k++) {
      v[k] = bd_csv_at(c, r, col[k]);
      if (unit[k]) v[k] = bd_unit_from_si(unit[k], v[k]);
    }
    if (mode == SER_STEPS && n > 1) {
      if (v[1] != 0) held = v[1];
      else v[1] = held;
    }
    int put = 1;
    if (mode == SER_LINES) put = (r - r0) % stride == 0 || r == c->nrows - 1;
    if (mode == SER_STEPS && r > r0 && r < c->nrows - 1) {
      put = 0;
      for (int k = 1; k < n; k++) put |= v[k] != prev[k];
    }
    for (int k = 0; k < n; k++) prev[k] = v[k];
    if (!put) continue;
    for (int k = 0; k < n; k++) fprintf(f, "%s%.9g", k ? " " : "", v[k]);
    fputc('\n', f);
  }
  const int bad = ferror(f);
  if (fclose(f) != 0 || bad) return bd_err_set(e, p->out, 0, "cannot write the plot data");
  return 0;
}

int cmd_plot(int argc, char **argv) {
  static const struct option lo[] = {
      {"output", required_argument, NULL, 'o'}, {"kind", required_argument, NULL, 'k'},
      {"map", required_argument, NULL, 'm'},    {"columns", required_argument, NULL, 'c'},
      {"speed-unit", required_argument, NULL, 1}, {"lhv", required_argument, NULL, 2},
      {"title", required_argument, NULL, 3},    {"size", required_argument, NULL, 4},
      {"marks", required_argument, NULL, 5},    {"help", no_argument, NULL, 'h'},
      {NULL, 0, NULL, 0}};
  const char *out = NULL, *mapfile = NULL, *title = NULL, *speed_unit = NULL, *marks = NULL;
  const char *cols[S_N] = {NULL};
  cli_strs keep = {0};
  plot_kind kind = K_SPEED;
  double lhv = 0;
  int width = 900, height = 600, rc = CLI_ERROR, ch;
  bd_csv *c = NULL;
  en_map *m = NULL;
  pl_plot *p = NULL;
  double *ow = NULL, *oT = NULL;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, ":o:k:m:c:h", lo, NULL)) != -1) {
    switch (ch) {
      case 'o': out = optarg; break;
      case 'k': {
        int k = 0;
        while (k < 4 && strcmp(kind_names[k], optarg)) k++;
        if (k == 4) {
          cli_usage_error("plot", "--kind '%s': speed, gear, fuel or operating", optarg);
          goto out;
        }
        kind = (plot_kind)k;
        break;
      }
      case 'm': mapfile = optarg; break;
      case 'c': {
        char *s = NULL;
        int r = parse_columns(optarg, &s, cols);
        if (s) cli_strs_add(&keep, s);
        if (r) goto out;
        break;
      }
      case 1: speed_unit = optarg; break;
      case 2: {
        char *end;
        lhv = strtod(optarg, &end) * 1e6;
        if (end == optarg || *end || !(lhv > 0) || !isfinite(lhv)) {
          cli_usage_error("plot", "--lhv '%s' is not a positive number (MJ/kg)", optarg);
          goto out;
        }
        break;
      }
      case 3: title = optarg; break;
      case 5:
        if (check_marks(optarg)) goto out;
        marks = optarg;
        break;
      case 4:
        if (cli_size_arg("plot", optarg, &width, &height)) goto out;
        break;
      case 'h':
        fputs(plot_help, stdout);
        rc = CLI_OK;
        goto out;
      case ':': cli_usage_error("plot", "option '%s' needs a value", argv[optind - 1]); goto out;
      default: cli_usage_error("plot", "unknown option '%s'", argv[optind - 1]); goto out;
    }
  }
  if (optind >= argc) {
    cli_usage_error("plot", "missing RESULT.csv");
    goto out;
  }
  const char *result = argv[optind++];
  if (optind < argc) {
    cli_usage_error("plot", "unexpected argument '%s'", argv[optind]);
    goto out;
  }
  if (!out) {
    cli_usage_error("plot", "-o OUT.png|svg|pdf is required");
    goto out;
  }
  if (kind == K_OPERATING && !mapfile) {
    cli_usage_error("plot", "--kind operating needs --map MAP.csv (the engine map)");
    goto out;
  }
  bd_unit su;
  if (speed_unit && (bd_unit_parse(speed_unit, &su) || su.dim[0] != 1 || su.dim[1] != 0 ||
                     su.dim[2] != -1 || su.dim[3] || su.dim[4])) {
    cli_usage_error("plot", "--speed-unit '%s' is not a unit of speed (e.g. mph, km/h, m/s)",
                    speed_unit);
    goto out;
  }

  {
    cli_inputs in = {0};
    cli_inputs_add(&in, result);
    cli_inputs_add(&in, mapfile);
    const int refused = cli_output_ok(out, &in);
    cli_inputs_free(&in);
    if (refused) goto out;
  }
  bd_err e = {0};
  char gp[4096];
  if (pl_gnuplot_find(out, gp, sizeof gp, &e)) goto fail; /* before reading anything */
  if (!(c = bd_csv_read(result, &e))) goto fail;
  const char *kn = kind_names[kind];
  char base[256], tb[512], path[4096], q[4096], ul[64];
  const char *slash = strrchr(result, '/');
  snprintf(base, sizeof base, "%s", slash ? slash + 1 : result);
  if (kind == K_OPERATING) {
    const int cw = signal_col(c, S_ENGW, cols, kn, 1, &e), ct = signal_col(c, S_ENGT, cols, kn, 1, &e);
    if (cw < 0 || ct < 0) goto fail;
    if (!(m = en_map_read(mapfile, &e))) goto fail;
    if (!lhv) lhv = m->lhv;
    if (!(lhv > 0)) {
      bd_err_set(&e, mapfile, 0, "the map's header gives no lhv_MJ_per_kg; give --lhv MJ/kg");
      goto fail;
    }
    const int step = c->nrows > MAX_DOTS ? (c->nrows + MAX_DOTS - 1) / MAX_DOTS : 1;
    const int n = (c->nrows + step - 1) / step;
    ow = malloc(sizeof(double) * (size_t)n);
    oT = malloc(sizeof(double) * (size_t)n);
    if (!ow || !oT) {
      bd_err_set(&e, NULL, 0, "alphasim plot: out of memory");
      goto fail;
    }
    for (int i = 0; i < n; i++) {
      ow[i] = bd_csv_at(c, i * step, cw);
      oT[i] = bd_csv_at(c, i * step, ct);
    }
    if (!title) {
      snprintf(tb, sizeof tb, "%s: engine operating points on %s", base,
               strrchr(mapfile, '/') ? strrchr(mapfile, '/') + 1 : mapfile);
      title = tb;
    }
    if (!(p = pl_open(out, width, height, &e))) goto fail;
    char lab[64];
    snprintf(lab, sizeof lab, "operating points (%d%s)", n, step > 1 ? ", decimated" : "");
    const pl_map_opts o = {.title = title, .lhv = lhv, .w = ow, .T = oT, .n = n, .label = lab,
                           .dots = 1};
    if (pl_map(p, m, &o, &e)) goto fail;
  } else {
    const int ctime = signal_col(c, S_TIME, cols, kn, 1, &e);
    if (ctime < 0) goto fail;
    if (!(p = pl_open(out, width, height, &e))) goto fail;
    pl_cmd(p, "set xlabel 'time [s]'\nset grid lc rgb '#c0c0c0' lw 0.5 dt 3\n"
              "set key top right opaque\nset xtics nomirror out\nset ytics nomirror out\n"
              "set autoscale xfix\n");
    if (kind == K_SPEED) {
      const int ca = signal_col(c, S_TARGET, cols, kn, 1, &e), cb = signal_col(c, S_SPEED, cols, kn, 1, &e);
      if (ca < 0 || cb < 0) goto fail;
      const bd_unit *u = speed_unit ? &su : c->has_unit[cb] ? &c->unit[cb] : NULL;
      if (speed_unit)
        snprintf(ul, sizeof ul, "%s", speed_unit);
      else
        unit_label(c, cb, "m/s", ul, sizeof ul);
      const int cc[3] = {ctime, ca, cb};
      const bd_unit *uu[3] = {NULL, u, u};
      if (series(p, c, cc, uu, 3, SER_LINES, path, sizeof path, &e)) goto fail;
      /* the speed tolerance of the test procedures, 2 mph (40 CFR 86.115-78), in the axis' unit */
      bd_unit mph;
      bd_unit_parse("mph", &mph);
      const double band = u ? bd_unit_from_si(u, bd_unit_to_si(&mph, 2.0)) : bd_unit_to_si(&mph, 2.0);
      if (!title) snprintf(tb, sizeof tb, "%s: vehicle speed", base);
      pl_cmd(p, "data = %s\n", pl_quoted(path, q, sizeof q));
      pl_cmd(p, "set multiplot title %s\nset lmargin 10\nset rmargin 4\n"
                "set size 1,0.70\nset origin 0,0.28\nunset xlabel\nset format x ''\n",
             pl_quoted(title ? title : tb, q, sizeof q));
      draw_marks(p, marks, 1);
      /* the vehicle under the target, the target on top in a thin dark line */
      pl_cmd(p, "set ylabel 'speed [%s]'\nset yrange [0:*]\n"
                "plot data using 1:3 with lines lw 2.2 lc rgb '#1f5fa8' title 'vehicle', \\\n"
                "  '' using 1:2 with lines lw 0.8 lc rgb '#202020' title 'target'\n", ul);
      pl_cmd(p, "unset label\nset size 1,0.27\nset origin 0,0.02\nset xlabel 'time [s]'\n"
                "set format x\nset ylabel 'error [%s]'\nset yrange [%g:%g]\nset ytics %g\n"
                "set key top right opaque\n"
                "plot data using 1:($3-$2) with lines lw 1 lc rgb '#1f5fa8' title 'vehicle - "
                "target', \\\n  %g with lines dt 2 lc rgb '#c0392b' title '+-2 mph', "
                "%g with lines dt 2 lc rgb '#c0392b' notitle\nunset multiplot\n",
             ul, -2.5 * band, 2.5 * band, band, band, -band);
    } else if (kind == K_GEAR) {
      const int cg = signal_col(c, S_GEAR, cols, kn, 1, &e);
      if (cg < 0) goto fail;
      const int cl = signal_col(c, S_LOCKUP, cols, kn, 0, &e);
      if (cl == -2) goto fail;
      const int cc[3] = {ctime, cg, cl};
      const bd_unit *uu[3] = {NULL, NULL, NULL};
      /* the gear held through each shift (the log's 0 while the clutches change over) */
      if (series(p, c, cc, uu, cl >= 0 ? 3 : 2, SER_STEPS, path, sizeof path, &e)) goto fail;
      double gmax = 0;
      for (int r = 0; r < c->nrows; r++) gmax = fmax(gmax, bd_csv_at(c, r, cg));
      if (!title) snprintf(tb, sizeof tb, "%s: gear%s", base, cl >= 0 ? " and lockup" : "");
      pl_cmd(p, "data = %s\n", pl_quoted(path, q, sizeof q));
      if (cl >= 0)
        pl_cmd(p, "set multiplot title %s\nset lmargin 10\nset rmargin 4\n"
                  "set size 1,0.68\nset origin 0,0.30\nunset xlabel\nset format x ''\n",
               pl_quoted(title ? title : tb, q, sizeof q));
      else
        pl_cmd(p, "set title %s\n", pl_quoted(title ? title : tb, q, sizeof q));
      draw_marks(p, marks, 1);
      pl_cmd(p, "set ylabel 'gear'\nset yrange [0.5:%g]\nset ytics 1\n"
                "plot data using 1:2 with steps lw 1.5 lc rgb '#1f5fa8' title 'gear'\n",
             ceil(gmax) + 0.5);
      if (cl >= 0)
        pl_cmd(p, "unset label\nset size 1,0.30\nset origin 0,0.02\nset xlabel 'time [s]'\n"
                  "set format x\nset ylabel 'lockup'\nset yrange [-0.15:1.15]\nset ytics "
                  "('open' 0, 'locked' 1)\nplot data using 1:3 with fillsteps fs solid 0.35 "
                  "lc rgb '#c0392b' title 'converter lockup'\nunset multiplot\n");
    } else {
      const int cf = signal_col(c, S_FUEL, cols, kn, 1, &e);
      if (cf < 0) goto fail;
      unit_label(c, cf, "kg", ul, sizeof ul);
      const int cc[2] = {ctime, cf};
      const bd_unit *uu[2] = {NULL, c->has_unit[cf] ? &c->unit[cf] : NULL};
      if (series(p, c, cc, uu, 2, SER_LINES, path, sizeof path, &e)) goto fail;
      double last = bd_unit_from_si(&c->unit[cf], bd_csv_at(c, c->nrows - 1, cf));
      if (!title) snprintf(tb, sizeof tb, "%s: cumulative fuel (%.4g %s at the end)", base, last, ul);
      pl_cmd(p, "set title %s\nset ylabel 'fuel [%s]'\nset key top left opaque\n",
             pl_quoted(title ? title : tb, q, sizeof q), ul);
      draw_marks(p, marks, 1);
      pl_cmd(p, "plot %s using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'cumulative fuel'\n",
             pl_quoted(path, q, sizeof q));
    }
  }
  if (pl_run(p, &e)) goto fail;
  rc = CLI_OK;
  goto out;
fail:
  rc = cli_error(&e);
out:
  free(ow);
  free(oT);
  pl_close(p);
  en_map_free(m);
  bd_csv_free(c);
  for (int i = 0; i < keep.n; i++) free((void *)keep.v[i]);
  cli_strs_free(&keep);
  return rc;
}
