/* cmd_test.c: `alphasim test`: run a vehicle over the EPA test procedures and report CO2,
 * fuel economy, the energy audit and performance times. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bd.h"
#include "bd_block.h"
#include "bd_out.h"
#include "bd_tmp.h"
#include "blocks.h"
#include "cli.h"
#include "config.h"
#include "pl_gnuplot.h"
#include "pr_report.h"
#include "pr_run.h"

static const char test_help[] =
    "usage: alphasim test VEHICLE.xml [options]\n"
    "Run a vehicle diagram over the EPA test procedures and report, per phase and weighted,\n"
    "distance, fuel, CO2, CFR and volumetric fuel economy, engine efficiency, shifts and time\n"
    "outside the speed tolerance; the energy audit; performance times. Default: FTP-75, HWFET\n"
    "and US06, the combined result and the audits. Nothing is printed or written unless every\n"
    "run succeeds.\n\n"
    "  -c, --cycle LIST       tests to run, comma-separated: ftp, hwfet, us06, combined\n"
    "                         (= ftp,hwfet and their 55/45 combination), perf, or all; and\n"
    "                         one speed trace FILE.csv of your own (time and speed columns\n"
    "                         with units, as data/cycles/: one warm run over the whole trace,\n"
    "                         the same table; JSON key 'cycle')\n"
    "      --json             print the results as JSON (schema in doc/procedures.md)\n"
    "  -a, --audit            print each test's energy audit (default when no --cycle)\n"
    "      --vintage V        cold-start adjustment of the FTP, paper Table 6: past, present\n"
    "                         or future (default: the vehicle's, its test_meter's vintage)\n"
    "      --fuel NAME        test fuel from DATA/fuels.csv (default tier2_cert)\n"
    "      --series DIR       write each run's logged signals to DIR/<run>.csv (ftp_bags12,\n"
    "                         ftp_bag3, hwfet, us06, perf)\n"
    "      --plots DIR        also draw each run's speed trace, gear and lockup, cumulative\n"
    "                         fuel and engine operating points over the engine's efficiency\n"
    "                         map as DIR/<run>_<kind>.png (with gnuplot; the series go to\n"
    "                         DIR too unless --series names another directory); gnuplot\n"
    "                         is looked for before anything runs\n"
    "  -l, --log PATTERN      also log block outputs matching PATTERN into the series (as\n"
    "                         for 'alphasim run': 'vehicle/engine/electrical/battery.SOC',\n"
    "                         'vehicle/transmission/*'; repeatable; needs --series or --plots)\n"
    "  -s, --set NAME=VALUE   override a root parameter, or INST/.../NAME a subsystem's:\n"
    "                         a bare number is in the parameter's unit (repeatable)\n"
    "      --data DIR         data directory with fuels.csv and cycles/ (default: $ALPHASIM_DATA,\n"
    "                         else the installed data, else the source tree's)\n"
    "      --max-steps N      refuse a run of more than N steps (default 1e8; doc/security.md)\n"
    "      --max-log-size SIZE  fail a run whose series CSV grows past SIZE bytes (K, M, G\n"
    "                         suffixes; default 1G)\n"
    "  -h, --help             this text\n\n"
    "The vehicle diagram has a root parameter 'cycle' (the procedures set it to each cycle's\n"
    "CSV), one test_meter block and optionally one energy_audit block (doc/procedures.md).\n";

/* Parse a --cycle list into want[PR_NTEST] and *combined; a name ending in .csv is a speed
 * trace of the user's (*file, at most one). */
static int parse_cycles(const char *list, int *want, int *combined, char **file) {
  char *buf = strdup(list);
  if (!buf) return cli_usage_error("test", "out of memory");
  int rc = 0, n = 0;
  for (char *sv = NULL, *tok = strtok_r(buf, ", ", &sv); tok; tok = strtok_r(NULL, ", ", &sv)) {
    n++;
    const pr_test_def *d = pr_test_find(tok);
    const size_t tl = strlen(tok);
    if (d) {
      want[d->id] = 1;
    } else if (tl > 4 && !strcasecmp(tok + tl - 4, ".csv")) {
      if (*file) {
        rc = cli_usage_error("test", "--cycle: one speed trace at a time ('%s', then '%s')", *file,
                             tok);
        break;
      }
      if (!(*file = strdup(tok))) {
        rc = cli_usage_error("test", "out of memory");
        break;
      }
      want[PR_CYCLE] = 1;
    } else if (!strcmp(tok, "combined")) {
      *combined = want[PR_FTP] = want[PR_HWFET] = 1;
    } else if (!strcmp(tok, "all")) {
      for (int i = 0; i < PR_NTEST; i++) want[i] |= i != PR_CYCLE;
      *combined = 1;
    } else {
      rc = cli_usage_error("test", "--cycle: unknown test '%s' (ftp, hwfet, us06, combined, "
                           "perf, all, or a speed trace FILE.csv)", tok);
      break;
    }
  }
  if (!rc && !n) rc = cli_usage_error("test", "--cycle: empty list");
  free(buf);
  return rc;
}

/* Before the runs (step 0): refuse a series file that is one of the command's inputs and
 * register the temporary names (removed on signals). After them: move each temporary to its
 * place (step 1, commit) or remove it (step 2). */
static int series_files(const pr_opts *o, const int *want, int step, const cli_inputs *in) {
  int rc = 0;
  pr_opts final = *o;
  final.series_suffix = "";
  for (int id = 0; id < PR_NTEST; id++) {
    if (!want[id]) continue;
    for (int k = 0; k < pr_test_def_of(o, (pr_test_id)id)->nrun; k++) {
      char *tmp = pr_series_path(o, (pr_test_id)id, k), *dst = pr_series_path(&final, id, k);
      if (!tmp || !dst) {
        rc = -1;
      } else if (step == 0) {
        if (cli_output_ok(dst, in)) rc = -1;
        bd_tmp_add(tmp, 0);
      } else if (access(tmp, F_OK) == 0) {
        bd_err e = {0};
        if (step == 2)
          unlink(tmp);
        else if (bd_out_move(tmp, dst, NULL, 0, &e))
          rc = cli_error(&e);
      }
      if (step > 0) bd_tmp_remove(tmp);
      free(tmp);
      free(dst);
    }
  }
  return rc;
}

/* The engine map the vehicle's engine block reads (its 'map' parameter), or NULL (no engine
 * block, or the vehicle does not load): for the operating-point pictures. malloc'd. */
static char *engine_map(const char *vehicle, const cli_strs *set) {
  bd_opts o = {0};
  o.registry = bk_registry;
  o.set = (const char *const *)set->v;
  o.nset = set->n;
  bd_err e = {0};
  bd_model *m = bd_model_load(vehicle, &o, &e);
  if (!m) return NULL;
  char *map = NULL;
  for (int i = 0; i < bd_model_nblocks(m) && !map; i++) {
    const bd_block *b = bd_model_block(m, i);
    if (strcmp(b->type->name, "engine")) continue;
    for (int p = 0; p < b->type->n_params; p++)
      if (!strcmp(b->type->params[p].name, "map") && bd_string(b, p))
        map = strdup(bd_string(b, p));
  }
  bd_model_free(m);
  return map;
}

/* --plots: for every run's series DIR/<run>.csv, DIR/<run>_{speed,gear,fuel,operating}.png
 * (operating when the vehicle has an engine block with a map), drawn by `alphasim plot`. */
static int draw_plots(const pr_opts *o, const int *want, const char *vehicle,
                      const cli_strs *set, const char *dir, const pr_results *res) {
  static const char *const kinds[] = {"speed", "gear", "fuel", "operating"};
  pr_opts final = *o;
  final.series_suffix = "";
  char *map = engine_map(vehicle, set);
  int rc = 0;
  for (int id = 0; id < PR_NTEST && !rc; id++) {
    if (!want[id]) continue;
    for (int k = 0; k < pr_test_def_of(o, (pr_test_id)id)->nrun && !rc; k++) {
      char *csv = pr_series_path(&final, (pr_test_id)id, k);
      if (!csv) return -1;
      /* the title: vehicle, test, run and result; the run's phases as marks */
      const pr_test_def *td = pr_test_def_of(o, (pr_test_id)id);
      const char *vb = strrchr(vehicle, '/') ? strrchr(vehicle, '/') + 1 : vehicle;
      const size_t vl = strlen(vb) > 4 && !strcmp(vb + strlen(vb) - 4, ".xml") ? strlen(vb) - 4
                                                                               : strlen(vb);
      char title[512], marks[256] = "";
      const pr_test_result *tr = res ? &res->test[id] : NULL;
      if (tr && tr->done && id != PR_PERF)
        snprintf(title, sizeof title, "%.*s: %s%s%s, %.1f g/mi CO2, %.1f mpg", (int)vl, vb,
                 td->title, td->nrun > 1 ? " run " : "", td->nrun > 1 ? td->run_name[k] : "",
                 tr->weighted.co2_g_per_mi, tr->weighted.mpg_cfr);
      else
        snprintf(title, sizeof title, "%.*s: %s%s%s", (int)vl, vb, td->title,
                 td->nrun > 1 ? " run " : "", td->nrun > 1 ? td->run_name[k] : "");
      size_t ml = 0;
      for (int ph = 0; ph < td->nphase; ph++)
        for (int sg = 0; sg < td->phase[ph].nseg && td->phase[ph].run == k; sg++)
          if (ml + 40 < sizeof marks)
            ml += (size_t)snprintf(marks + ml, sizeof marks - ml, "%s%g:%s", ml ? "," : "",
                                   td->phase[ph].seg[sg].t0_s, td->phase[ph].name);
      static const char *const what[] = {"speed", "gear and lockup", "cumulative fuel",
                                         "engine operating points"};
      for (size_t j = 0; j < sizeof kinds / sizeof kinds[0] && !rc; j++) {
        if (j == 3 && !map) continue;
        char out[4096], tj[640];
        snprintf(out, sizeof out, "%s/%s_%s.png", dir, td->run_name[k], kinds[j]);
        snprintf(tj, sizeof tj, "%s (%s)", title, what[j]);
        /* the operating points have no time axis: the map instead of the marks */
        char *args[] = {"plot", csv, "-o", out, "--kind", (char *)kinds[j], "--title", tj,
                        j == 3 ? "--map" : "--marks", j == 3 ? map : marks, NULL};
        if (cmd_plot(j == 3 || ml ? 10 : 8, args) != CLI_OK) rc = -1;
      }
      free(csv);
    }
  }
  free(map);
  return rc;
}

int cmd_test(int argc, char **argv) {
  static const struct option lo[] = {
      {"cycle", required_argument, NULL, 'c'}, {"json", no_argument, NULL, 1},
      {"audit", no_argument, NULL, 'a'},       {"vintage", required_argument, NULL, 2},
      {"fuel", required_argument, NULL, 3},    {"series", required_argument, NULL, 4},
      {"set", required_argument, NULL, 's'},   {"data", required_argument, NULL, 5},
      {"plots", required_argument, NULL, 6},   {"help", no_argument, NULL, 'h'},
      {"max-steps", required_argument, NULL, 7}, {"max-log-size", required_argument, NULL, 8},
      {"log", required_argument, NULL, 'l'},   {NULL, 0, NULL, 0}};
  int want[PR_NTEST] = {0}, combined = 0, json = 0, audit = 0, any_cycle = 0, rc = CLI_ERROR;
  int series_started = 0, ch;
  const char *fuel_name = "tier2_cert", *series = NULL, *data_opt = NULL, *plots = NULL;
  int vintage = -1; /* -1: the vehicle's (its test_meter's vintage) */
  long max_steps = 0;         /* 0: the runtime's default budgets */
  long long max_log_bytes = 0;
  cli_strs set = {0}, logs = {0};
  cli_inputs prov_in = {0};
  bd_model *prov_model = NULL; /* the vehicle, for its resolved root parameters */
  const char *made_dir = NULL; /* --plots DIR made by this command */
  char *cycle_file = NULL;      /* --cycle FILE.csv: a speed trace of the user's */
  pr_test_def cycle_def;        /* ... its test */
  char cycle_name[256];
  pr_results *res = NULL;
  char suffix[64];
  pr_opts po = {0};
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, ":c:as:l:h", lo, NULL)) != -1) {
    switch (ch) {
      case 'c':
        any_cycle = 1;
        if (parse_cycles(optarg, want, &combined, &cycle_file)) goto out;
        break;
      case 1: json = 1; break;
      case 'a': audit = 1; break;
      case 2: {
        int v = pr_vintage_parse(optarg);
        if (v < 0) {
          cli_usage_error("test", "--vintage: '%s' is not past, present or future", optarg);
          goto out;
        }
        vintage = v;
        break;
      }
      case 3: fuel_name = optarg; break;
      case 4: series = optarg; break;
      case 's':
        if (cli_strs_add(&set, optarg)) {
          fprintf(stderr, "alphasim test: out of memory\n");
          goto out;
        }
        break;
      case 'l':
        if (cli_strs_add(&logs, optarg)) {
          fprintf(stderr, "alphasim test: out of memory\n");
          goto out;
        }
        break;
      case 5: data_opt = optarg; break;
      case 6: plots = optarg; break;
      case 7:
        if (cli_steps_arg("test", optarg, &max_steps)) goto out;
        break;
      case 8:
        if (cli_bytes_arg("test", "--max-log-size", optarg, &max_log_bytes)) goto out;
        break;
      case 'h':
        fputs(test_help, stdout);
        rc = CLI_OK;
        goto out;
      case ':': cli_usage_error("test", "option '%s' needs a value", argv[optind - 1]); goto out;
      default:
        if (optopt)
          cli_usage_error("test", "unknown option '-%c'", optopt);
        else
          cli_usage_error("test", "unknown option '%s'", argv[optind - 1]);
        goto out;
    }
  }
  if (optind >= argc) {
    cli_usage_error("test", "missing VEHICLE.xml");
    goto out;
  }
  const char *vehicle = argv[optind++];
  if (optind < argc) {
    cli_usage_error("test", "unexpected argument '%s'", argv[optind]);
    goto out;
  }
  if (!any_cycle) {
    want[PR_FTP] = want[PR_HWFET] = want[PR_US06] = 1;
    combined = 1;
    audit = 1;
  }
  const char *data = cli_data_dir(data_opt);
  if (!data) {
    fprintf(stderr, "alphasim test: no data directory with fuels.csv (give --data DIR or set "
                    "ALPHASIM_DATA)\n");
    goto out;
  }
  if (!cli_is_dir(data)) {
    fprintf(stderr, "alphasim test: --data %s: not a directory\n", data);
    goto out;
  }
  /* --plots DIR is made when it does not exist (and removed again, if still empty, when the
   * command fails: nothing is left behind) */
  if (plots && access(plots, F_OK) != 0 && errno == ENOENT) {
    if (mkdir(plots, 0777) != 0) {
      fprintf(stderr, "alphasim test: --plots %s: cannot make the directory: %s\n", plots,
              strerror(errno));
      goto out;
    }
    made_dir = plots;
  }
  if (plots && !cli_is_dir(plots)) {
    fprintf(stderr, "alphasim test: --plots %s: not a directory\n", plots);
    goto out;
  }
  if (plots) { /* before anything is run, printed or written */
    char gp[4096];
    bd_err ge = {0};
    if (pl_gnuplot_find("alphasim test --plots", gp, sizeof gp, &ge)) {
      rc = cli_error(&ge);
      goto out;
    }
  }
  if (plots && !series) series = plots; /* the pictures are drawn from the series */
  if (logs.n && !series) {
    cli_usage_error("test", "--log adds signals to the series: give --series DIR (or --plots DIR)");
    goto out;
  }
  if (series && !cli_is_dir(series)) {
    fprintf(stderr, "alphasim test: --series %s: not a directory\n", series);
    goto out;
  }
  res = calloc(1, sizeof *res);
  if (!res) {
    fprintf(stderr, "alphasim test: out of memory\n");
    goto out;
  }
  bd_err e = {0};
  char fuels[4096];
  snprintf(fuels, sizeof fuels, "%s/fuels.csv", data);
  if (pr_fuel_load(fuels, fuel_name, &res->fuel, &e)) {
    rc = cli_error(&e);
    goto out;
  }
  res->vehicle = vehicle;
  /* provenance: the version, the overrides and every file the results come from */
  res->prov.version = PACKAGE_VERSION;
  res->prov.set = (const char *const *)set.v;
  res->prov.nset = set.n;
  cli_inputs_add_diagram(&prov_in, vehicle, &set);
  cli_inputs_add(&prov_in, fuels);
  for (int id = 0; id < PR_NTEST; id++) {
    if (!want[id] || (!pr_tests[id].cycle_file && id != PR_CYCLE)) continue;
    char cyc[4096];
    if (id == PR_CYCLE)
      snprintf(cyc, sizeof cyc, "%s", cycle_file);
    else
      snprintf(cyc, sizeof cyc, "%s/%s", data, pr_tests[id].cycle_file);
    int dup = 0;
    for (int i = 0; i < prov_in.n; i++) dup |= !strcmp(prov_in.v[i], cyc);
    if (!dup) cli_inputs_add(&prov_in, cyc);
  }
  /* the vehicle's root parameters as resolved with the overrides (the model kept until the
   * report is written: the texts are its) */
  {
    bd_opts mo = {0};
    mo.registry = bk_registry;
    mo.set = (const char *const *)set.v;
    mo.nset = set.n;
    mo.keep_on_error = 1;
    bd_err me = {0};
    prov_model = bd_model_load(vehicle, &mo, &me);
    const int np = prov_model ? bd_model_root_nparams(prov_model) : 0;
    for (int i = 0; i < np && res->prov.nparams < PR_MAX_PARAMS; i++) {
      const char *nm, *tx, *un;
      if (bd_model_root_param_at(prov_model, i, &nm, &tx, &un)) continue;
      double si;
      bd_err pe = {0};
      const int k = res->prov.nparams++;
      res->prov.param[k].name = nm;
      res->prov.param[k].text = tx ? tx : "";
      res->prov.param[k].unit = un;
      res->prov.param[k].si = bd_model_root_param(prov_model, nm, &si, &pe) ? NAN : si;
    }
  }
  for (int i = 0; i < prov_in.n && res->prov.ninputs < PR_MAX_INPUTS; i++) {
    int dup = 0; /* a file read twice is listed once */
    for (int j = 0; j < res->prov.ninputs; j++) dup |= !strcmp(res->prov.input[j], prov_in.v[i]);
    if (!dup) res->prov.input[res->prov.ninputs++] = prov_in.v[i];
  }
  snprintf(suffix, sizeof suffix, ".part-%ld", (long)getpid());
  po.data_dir = data;
  po.fuel = &res->fuel;
  po.vintage = vintage;
  po.series_dir = series;
  po.series_suffix = suffix;
  if (cycle_file) { /* before anything runs: a trace that is no cycle is bad input */
    if (pr_cycle_def(cycle_file, &cycle_def, cycle_name, sizeof cycle_name, &e)) {
      rc = cli_error(&e);
      goto out;
    }
    po.cycle_def = &cycle_def;
    po.cycle_path = cycle_file;
  }
  pr_vehicle veh = {vehicle, bk_registry, set.v, set.n};
  veh.log = logs.v;
  veh.nlog = logs.n;
  veh.max_steps = max_steps;
  veh.max_log_bytes = max_log_bytes;
  if (series) {
    cli_inputs in = {0};
    cli_inputs_add_diagram(&in, vehicle, &set);
    cli_inputs_add(&in, fuels);
    if (cycle_file) cli_inputs_add(&in, cycle_file); /* a series named as the trace: refused */
    series_started = 1;
    const int refused = series_files(&po, want, 0, &in);
    cli_inputs_free(&in);
    if (refused) goto out;
    bd_out_set_notice(NULL); /* the .part files are this command's own temporaries */
  }
  for (int id = 0; id < PR_NTEST; id++) {
    if (!want[id]) continue;
    if (pr_run_test(&veh, (pr_test_id)id, &po, &res->test[id], &e)) {
      rc = cli_error(&e);
      goto out;
    }
    if (audit && !res->test[id].has_audit) {
      fprintf(stderr, "%s: --audit: the vehicle diagram has no energy_audit block\n", vehicle);
      goto out;
    }
  }
  res->vintage = res->test[PR_FTP].done ? res->test[PR_FTP].vintage
                 : vintage >= 0              ? (pr_vintage)vintage
                                             : PR_PRESENT;
  pr_cold_start(res->vintage, &res->cold_bag1, &res->cold_bag2);
  if (res->test[PR_FTP].done && res->test[PR_FTP].cold_simulated) {
    res->cold_simulated = 1;
    res->cold_bag1 = res->cold_bag2 = 0;
  }
  if (combined) pr_results_combine(res);
  if (json)
    pr_report_json(stdout, res);
  else
    pr_report_print(stdout, res, audit);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "alphasim test: writing the results failed\n");
    goto out;
  }
  if (series_started) {
    series_started = 0;
    bd_out_set_notice(stderr);
    if (series_files(&po, want, 1, NULL)) goto out;
  }
  if (plots && draw_plots(&po, want, vehicle, &set, plots, res)) goto out;
  rc = CLI_OK;
out:
  if (series_started) series_files(&po, want, 2, NULL);
  free(res);
  cli_strs_free(&set);
  cli_strs_free(&logs);
  cli_inputs_free(&prov_in);
  bd_model_free(prov_model);
  free(cycle_file);
  if (made_dir && rc != CLI_OK) rmdir(made_dir); /* only when empty */
  return rc;
}
