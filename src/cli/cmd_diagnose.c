/* cmd_diagnose.c: `alphasim diagnose`: close the loop with measured data: residual, the effect
 * that explains it, the diagram with it added, the error before and after. */
#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bd_netlist.h"
#include "blocks.h"
#include "cli.h"
#include "pl_gnuplot.h"
#include "pr_diag.h"

static const char diagnose_help[] =
    "usage: alphasim diagnose VEHICLE.xml MEASURED.csv [MORE.csv ...] [options]\n"
    "Simulate the vehicle on each measured test's speed trace, compare the fuel, attribute the\n"
    "residual to effects of the library (doc/effects.md), add the significant ones to a copy\n"
    "of the diagram, calibrate them within their physical bounds and report the error before\n"
    "and after (doc/diagnose.md).\n\n"
    "  -o, --output NEW.xml   write the diagram with the effects added (never over a file the\n"
    "                         command reads; through a symlink; '-' the standard output)\n"
    "      --validate FILE    a test the updated model is applied to unchanged (repeatable)\n"
    "      --json             print one JSON object instead of the tables\n"
    "      --plots DIR        pictures: measured vs before vs after fuel rate, residual,\n"
    "                         cumulative fuel (DIR/<test name without extension>_diagnose.png)\n"
    "      --warm FILE        the test starts with a warm engine (repeatable; 'all': every\n"
    "                         test); otherwise a test's first run starts cold, later runs\n"
    "                         after their measured engine-off soak\n"
    "      --time COLUMN, --speed COLUMN, --fuel COLUMN\n"
    "                         the measured channels (default: the Argonne D3 layout or the\n"
    "                         generic names time, speed, fuel; units from the header)\n"
    "      --engine-speed COLUMN, --gear COLUMN, --torque COLUMN, --current COLUMN\n"
    "                         optional channels\n"
    "      --density KG/M3    fuel density for a volumetric fuel column\n"
    "      --test-fuel NAME   the test fuel (DATA/fuels.csv) whose density a volumetric fuel\n"
    "                         column needs (the D3 column defaults to tier2_cert)\n"
    "      --phases LIST      NAME:T0-T1,... phases in file time (default: runs split at\n"
    "                         engine-off soaks, bags by the recognised cycle)\n"
    "      --effects LIST     consider only these effects (comma-separated)\n"
    "      --max-effects N    add at most N effects (default 8)\n"
    "      --jobs N           simulations at once (default: the CPUs, at most 4)\n"
    "  -s, --set NAME=VALUE   override a root parameter of the vehicle (repeatable)\n"
    "      --data DIR         data directory with fuels.csv and cycles/\n"
    "      --max-steps N      refuse a simulation of more than N steps (default 1e8)\n"
    "  -v, --verbose          progress on stderr\n"
    "  -h, --help             this text\n\n"
    "Exit status 0, or 2 on bad input (one message naming the file, row and column); nothing\n"
    "is written unless everything succeeded.\n";


int cmd_diagnose(int argc, char **argv) {
  enum { O_VAL = 1, O_JSON, O_PLOTS, O_WARM, O_TIME, O_SPEED, O_FUEL, O_ENG, O_GEAR, O_TRQ,
         O_CUR, O_DENS, O_TFUEL, O_PHASES, O_EFFECTS, O_MAXFX, O_JOBS, O_DATA, O_STEPS };
  static const struct option lo[] = {
      {"output", required_argument, NULL, 'o'},      {"validate", required_argument, NULL, O_VAL},
      {"json", no_argument, NULL, O_JSON},           {"plots", required_argument, NULL, O_PLOTS},
      {"warm", required_argument, NULL, O_WARM},     {"time", required_argument, NULL, O_TIME},
      {"speed", required_argument, NULL, O_SPEED},   {"fuel", required_argument, NULL, O_FUEL},
      {"engine-speed", required_argument, NULL, O_ENG},
      {"gear", required_argument, NULL, O_GEAR},     {"torque", required_argument, NULL, O_TRQ},
      {"current", required_argument, NULL, O_CUR},   {"density", required_argument, NULL, O_DENS},
      {"test-fuel", required_argument, NULL, O_TFUEL},
      {"phases", required_argument, NULL, O_PHASES}, {"effects", required_argument, NULL, O_EFFECTS},
      {"max-effects", required_argument, NULL, O_MAXFX},
      {"jobs", required_argument, NULL, O_JOBS},     {"set", required_argument, NULL, 's'},
      {"data", required_argument, NULL, O_DATA},     {"verbose", no_argument, NULL, 'v'},
      {"max-steps", required_argument, NULL, O_STEPS},
      {"help", no_argument, NULL, 'h'},              {NULL, 0, NULL, 0}};
  pr_diag_opts o = {0};
  cli_strs set = {0};
  const char *out = NULL, *plots = NULL, *data_opt = NULL, *test_fuel = NULL;
  double density = 0;
  int json = 0, ch, rc = CLI_ERROR;
  pr_diag *D = NULL;
  pr_diag_result *r = NULL;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, ":o:s:vh", lo, NULL)) != -1) {
    char *end = NULL;
    switch (ch) {
      case 'o': out = optarg; break;
      case O_VAL:
        if (o.nvalidate >= PR_DIAG_MAX_FILES) {
          cli_usage_error("diagnose", "more than %d --validate tests", PR_DIAG_MAX_FILES);
          goto done;
        }
        o.validate[o.nvalidate++] = optarg;
        break;
      case O_JSON: json = 1; break;
      case O_PLOTS: plots = optarg; break;
      case O_WARM:
        if (o.nwarm >= PR_DIAG_MAX_FILES) {
          cli_usage_error("diagnose", "more than %d --warm tests", PR_DIAG_MAX_FILES);
          goto done;
        }
        o.warm[o.nwarm++] = optarg;
        break;
      case O_TIME: o.meas.time_col = optarg; break;
      case O_SPEED: o.meas.speed_col = optarg; break;
      case O_FUEL: o.meas.fuel_col = optarg; break;
      case O_ENG: o.meas.engine_speed_col = optarg; break;
      case O_GEAR: o.meas.gear_col = optarg; break;
      case O_TRQ: o.meas.torque_col = optarg; break;
      case O_CUR: o.meas.current_col = optarg; break;
      case O_DENS:
        density = strtod(optarg, &end);
        if (!end || *end || !(density > 0) || density > 5000) {
          cli_usage_error("diagnose", "--density: '%s' is not a density in kg/m^3 (> 0)", optarg);
          goto done;
        }
        break;
      case O_TFUEL: test_fuel = optarg; break;
      case O_PHASES: o.meas.phases = optarg; break;
      case O_EFFECTS: {
        o.only = optarg;
        char *buf = strdup(optarg);
        if (!buf) goto done;
        for (char *sv = NULL, *t = strtok_r(buf, ",", &sv); t; t = strtok_r(NULL, ",", &sv))
          if (!pr_effect_find(t)) {
            cli_usage_error("diagnose", "--effects: unknown effect '%s' (alphasim blocks lists "
                            "the effect blocks; doc/effects.md)", t);
            free(buf);
            goto done;
          }
        free(buf);
        break;
      }
      case O_MAXFX:
        o.max_effects = (int)strtol(optarg, &end, 10);
        if (!end || *end || o.max_effects < 0 || o.max_effects > PR_DIAG_MAX_ADDED) {
          cli_usage_error("diagnose", "--max-effects: '%s' is not 0..%d", optarg,
                          PR_DIAG_MAX_ADDED);
          goto done;
        }
        if (o.max_effects == 0) o.max_effects = -1; /* none */
        break;
      case O_JOBS:
        o.jobs = (int)strtol(optarg, &end, 10);
        if (!end || *end || o.jobs < 1 || o.jobs > 16) {
          cli_usage_error("diagnose", "--jobs: '%s' is not 1..16", optarg);
          goto done;
        }
        break;
      case 's':
        if (cli_strs_add(&set, optarg)) goto done;
        break;
      case O_DATA: data_opt = optarg; break;
      case O_STEPS:
        if (cli_steps_arg("diagnose", optarg, &o.max_steps)) goto done;
        break;
      case 'v': o.verbose++; break;
      case 'h':
        fputs(diagnose_help, stdout);
        rc = CLI_OK;
        goto done;
      case ':':
        cli_usage_error("diagnose", "option '%s' needs a value", argv[optind - 1]);
        goto done;
      default:
        if (optopt)
          cli_usage_error("diagnose", "unknown option '-%c'", optopt);
        else
          cli_usage_error("diagnose", "unknown option '%s'", argv[optind - 1]);
        goto done;
    }
  }
  if (optind >= argc) {
    cli_usage_error("diagnose", "missing VEHICLE.xml");
    goto done;
  }
  o.vehicle = argv[optind++];
  while (optind < argc) {
    if (o.nfiles >= PR_DIAG_MAX_FILES) {
      cli_usage_error("diagnose", "more than %d measured tests", PR_DIAG_MAX_FILES);
      goto done;
    }
    o.files[o.nfiles++] = argv[optind++];
  }
  if (!o.nfiles) {
    cli_usage_error("diagnose", "missing MEASURED.csv");
    goto done;
  }
  if (plots && !cli_is_dir(plots)) {
    fprintf(stderr, "alphasim diagnose: --plots %s: not a directory\n", plots);
    goto done;
  }
  bd_err e = {0};
  if (plots) { /* before the (long) diagnosis */
    char gp[4096];
    if (pl_gnuplot_find("alphasim diagnose --plots", gp, sizeof gp, &e)) {
      rc = cli_error(&e);
      goto done;
    }
  }
  const char *data = cli_data_dir(data_opt);
  if (!data || !cli_is_dir(data)) {
    fprintf(stderr, "alphasim diagnose: no data directory with fuels.csv (give --data DIR or "
                    "set ALPHASIM_DATA)\n");
    goto done;
  }
  pr_fuel fuel;
  char fuels[4096];
  snprintf(fuels, sizeof fuels, "%s/fuels.csv", data);
  if (out) { /* nothing the command reads may be written */
    cli_inputs in = {0};
    cli_inputs_add_diagram(&in, o.vehicle, &set);
    for (int i = 0; i < o.nfiles; i++) cli_inputs_add(&in, o.files[i]);
    for (int i = 0; i < o.nvalidate; i++) cli_inputs_add(&in, o.validate[i]);
    cli_inputs_add(&in, fuels);
    const int refused = cli_output_ok(out, &in);
    cli_inputs_free(&in);
    if (refused) goto done;
  }
  if (pr_fuel_load(fuels, test_fuel ? test_fuel : "tier2_cert", &fuel, &e)) {
    rc = cli_error(&e);
    goto done;
  }
  o.meas.density_kg_m3 = density > 0 ? density : test_fuel ? pr_fuel_density_kg_per_m3(&fuel) : 0;
  o.meas.d3_density_kg_m3 = pr_fuel_density_kg_per_m3(&fuel);
  static const char *const cyc[] = {"cycles/udds_mph.csv", "cycles/hwfet_mph.csv",
                                    "cycles/us06_mph.csv"};
  char cpath[3][4096];
  const char *refs[4];
  for (int i = 0; i < 3; i++) {
    snprintf(cpath[i], sizeof cpath[i], "%s/%s", data, cyc[i]);
    refs[i] = cpath[i];
  }
  refs[3] = NULL;
  o.meas.ref_cycles = refs;
  o.registry = bk_registry;
  o.set = set.v;
  o.nset = set.n;
  r = calloc(1, sizeof *r);
  if (!r) goto done;
  D = pr_diag_run(&o, r, &e);
  if (!D) {
    rc = cli_error(&e);
    goto done;
  }
  if (out && pr_diag_write(D, out, &e)) {
    rc = cli_error(&e);
    goto done;
  }
  if (plots && pr_diag_plots(D, plots, &e)) {
    rc = cli_error(&e);
    goto done;
  }
  if (json) /* the report on stderr when the diagram went to stdout (-o -) */
    pr_diag_json(cli_info(out), &o, r, out);
  else
    pr_diag_print(cli_info(out), &o, r);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "alphasim diagnose: writing the report failed\n");
    goto done;
  }
  rc = CLI_OK;
done:
  pr_diag_free(D);
  free(r);
  cli_strs_free(&set);
  return rc;
}
