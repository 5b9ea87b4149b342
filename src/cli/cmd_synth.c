/* cmd_synth.c: `alphasim synth`: write a synthetic measured test: the vehicle plus effects it
 * does not declare, through a 1 Hz fuel-meter chain, in the Argonne D3 layout. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "blocks.h"
#include "cli.h"
#include "pr_synth.h"

static const char synth_help[] =
    "usage: alphasim synth VEHICLE.xml --cycle NAME|FILE -o MEASURED.csv [options]\n"
    "Simulate the vehicle over a cycle with effects it does not declare and write what a\n"
    "chassis-dyno fuel meter would record at 1 Hz, in the Argonne D3 layout (doc/diagnose.md):\n"
    "a test for `alphasim diagnose`.\n\n"
    "  -c, --cycle NAME|FILE  udds, hwfet, us06 (DATA/cycles/NAME_mph.csv) or a cycle CSV\n"
    "  -o, --output FILE      the test (written atomically, never over an input)\n"
    "  -e, --effect NAME      add this effect (repeatable; doc/effects.md)\n"
    "  -p, --param K=V        a parameter of the last --effect (or EFFECT.K=V); V is an\n"
    "                         expression, units allowed: tau=120[s] (repeatable)\n"
    "      --warm             start with a warm engine (default: cold, 12 h soak)\n"
    "      --lag S            the meter reads S seconds late (default 0)\n"
    "      --window S         and averages over S seconds (default 1)\n"
    "      --dt S             sample interval (default 1 s)\n"
    "      --channels         also write engine speed and gear (Eng_Spd[rpm], Gear)\n"
    "      --noise SD         Gaussian noise on nonzero readings, g/s (default 0)\n"
    "      --noise-rel SD     and relative to the reading (default 0)\n"
    "      --quantum CCPS     readings rounded to this (default 0.001 cc/s, as D3 prints)\n"
    "      --seed N           random seed (default 1)\n"
    "      --drift T0:T1:F    a meter drift outside the effect library: readings scaled by\n"
    "                         1 + F (t - T0)/(T1 - T0) from T0 to T1 and 1 + F after\n"
    "      --test-fuel NAME   fuel whose density converts g/s to cc/s (default tier2_cert)\n"
    "  -s, --set NAME=VALUE   override a root parameter of the vehicle (repeatable)\n"
    "      --data DIR         data directory with fuels.csv and cycles/\n"
    "      --max-steps N      refuse a simulation of more than N steps (default 1e8)\n"
    "  -q, --quiet            no summary line\n"
    "  -h, --help             this text\n";

static int number(const char *opt, const char *s, double lo, double hi, double *v) {
  char *end = NULL;
  *v = strtod(s, &end);
  if (!end || *end || !(*v >= lo && *v <= hi))
    return cli_usage_error("synth", "%s: '%s' is not a number in %g..%g", opt, s, lo, hi);
  return 0;
}

int cmd_synth(int argc, char **argv) {
  enum { O_WARM = 1, O_LAG, O_WIN, O_NOISE, O_NREL, O_QUANT, O_SEED, O_DRIFT, O_TFUEL, O_DATA,
         O_DT, O_CHAN, O_STEPS };
  static const struct option lo[] = {
      {"cycle", required_argument, NULL, 'c'},  {"output", required_argument, NULL, 'o'},
      {"effect", required_argument, NULL, 'e'}, {"param", required_argument, NULL, 'p'},
      {"warm", no_argument, NULL, O_WARM},      {"lag", required_argument, NULL, O_LAG},
      {"window", required_argument, NULL, O_WIN}, {"noise", required_argument, NULL, O_NOISE},
      {"noise-rel", required_argument, NULL, O_NREL},
      {"quantum", required_argument, NULL, O_QUANT}, {"seed", required_argument, NULL, O_SEED},
      {"drift", required_argument, NULL, O_DRIFT}, {"test-fuel", required_argument, NULL, O_TFUEL},
      {"set", required_argument, NULL, 's'},    {"data", required_argument, NULL, O_DATA},
      {"dt", required_argument, NULL, O_DT},     {"channels", no_argument, NULL, O_CHAN},
      {"quiet", no_argument, NULL, 'q'},        {"help", no_argument, NULL, 'h'},
      {"max-steps", required_argument, NULL, O_STEPS},
      {NULL, 0, NULL, 0}};
  pr_synth_opts o = {0};
  o.window_s = 1;
  o.dt_s = 1;
  o.quantum_ccps = 0.001;
  o.seed = 1;
  cli_strs set = {0};
  const char *cycle = NULL, *out = NULL, *data_opt = NULL, *test_fuel = "tier2_cert";
  int quiet = 0, ch, rc = CLI_ERROR;
  double x;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, ":c:o:e:p:s:qh", lo, NULL)) != -1) {
    switch (ch) {
      case 'c': cycle = optarg; break;
      case 'o': out = optarg; break;
      case 'e': {
        const pr_effect *fx = pr_effect_find(optarg);
        if (!fx) {
          cli_usage_error("synth", "--effect: unknown effect '%s' (doc/effects.md)", optarg);
          goto done;
        }
        if (o.nfx >= PR_SYNTH_MAX_FX) {
          cli_usage_error("synth", "at most %d --effect", PR_SYNTH_MAX_FX);
          goto done;
        }
        o.fx[o.nfx++] = (pr_synth_fx){fx, 0, {0}, {0}};
        break;
      }
      case 'p': {
        char *eq = strchr(optarg, '=');
        if (!eq || eq == optarg) {
          cli_usage_error("synth", "--param '%s': expected NAME=VALUE", optarg);
          goto done;
        }
        *eq = '\0';
        pr_synth_fx *s = o.nfx ? &o.fx[o.nfx - 1] : NULL;
        char *dot = strchr(optarg, '.');
        const char *name = optarg;
        if (dot) {
          *dot = '\0';
          s = NULL;
          for (int i = 0; i < o.nfx; i++)
            if (!strcmp(o.fx[i].fx->name, optarg)) s = &o.fx[i];
          name = dot + 1;
        }
        if (!s) {
          cli_usage_error("synth", "--param %s: no such --effect before it", optarg);
          goto done;
        }
        if (s->nparam >= PR_SYNTH_MAX_PARAM) {
          cli_usage_error("synth", "too many --param for '%s'", s->fx->name);
          goto done;
        }
        s->name[s->nparam] = name;
        s->value[s->nparam++] = eq + 1;
        break;
      }
      case O_WARM: o.warm = 1; break;
      case O_LAG:
        if (number("--lag", optarg, 0, 4.5, &o.lag_s)) goto done;
        break;
      case O_WIN:
        if (number("--window", optarg, 0, 4, &o.window_s)) goto done;
        break;
      case O_NOISE:
        if (number("--noise", optarg, 0, 10, &o.noise_gps)) goto done;
        break;
      case O_NREL:
        if (number("--noise-rel", optarg, 0, 1, &o.noise_rel)) goto done;
        break;
      case O_QUANT:
        if (number("--quantum", optarg, 0, 1, &o.quantum_ccps)) goto done;
        break;
      case O_SEED:
        if (number("--seed", optarg, 0, 4294967295.0, &x)) goto done;
        o.seed = (unsigned long)x;
        break;
      case O_DRIFT: o.drift = optarg; break;
      case O_CHAN: o.channels = 1; break;
      case O_DT:
        if (number("--dt", optarg, 0.05, 5, &o.dt_s)) goto done;
        break;
      case O_TFUEL: test_fuel = optarg; break;
      case 's':
        if (cli_strs_add(&set, optarg)) goto done;
        break;
      case O_DATA: data_opt = optarg; break;
      case O_STEPS:
        if (cli_steps_arg("synth", optarg, &o.max_steps)) goto done;
        break;
      case 'q': quiet = 1; break;
      case 'h':
        fputs(synth_help, stdout);
        rc = CLI_OK;
        goto done;
      case ':': cli_usage_error("synth", "option '%s' needs a value", argv[optind - 1]); goto done;
      default:
        if (optopt)
          cli_usage_error("synth", "unknown option '-%c'", optopt);
        else
          cli_usage_error("synth", "unknown option '%s'", argv[optind - 1]);
        goto done;
    }
  }
  if (optind >= argc) {
    cli_usage_error("synth", "missing VEHICLE.xml");
    goto done;
  }
  o.vehicle = argv[optind++];
  if (optind < argc) {
    cli_usage_error("synth", "unexpected argument '%s'", argv[optind]);
    goto done;
  }
  if (!cycle || !out) {
    cli_usage_error("synth", "%s is required", !cycle ? "--cycle" : "-o");
    goto done;
  }
  const char *data = cli_data_dir(data_opt);
  if (!data || !cli_is_dir(data)) {
    fprintf(stderr, "alphasim synth: no data directory with fuels.csv (give --data DIR or set "
                    "ALPHASIM_DATA)\n");
    goto done;
  }
  char cpath[4096];
  if (!strchr(cycle, '/') && !strchr(cycle, '.'))
    snprintf(cpath, sizeof cpath, "%s/cycles/%s_mph.csv", data, cycle);
  else
    snprintf(cpath, sizeof cpath, "%s", cycle);
  o.cycle = cpath;
  bd_err e = {0};
  pr_fuel fuel;
  char fuels[4096];
  snprintf(fuels, sizeof fuels, "%s/fuels.csv", data);
  if (pr_fuel_load(fuels, test_fuel, &fuel, &e)) {
    rc = cli_error(&e);
    goto done;
  }
  o.fuel = &fuel;
  o.registry = bk_registry;
  o.set = set.v;
  o.nset = set.n;
  pr_synth_result r;
  if (pr_synth_run(&o, out, &r, &e)) {
    rc = cli_error(&e);
    goto done;
  }
  if (!quiet) {
    printf("synth: %s, %ld rows; fuel %.2f g with", out, r.rows, r.fuel_g);
    for (int i = 0; i < o.nfx; i++) printf("%s %s", i ? "," : "", o.fx[i].fx->name);
    printf("%s against %.2f g without (%+.2f %%); the readings integrate to %.2f g\n",
           o.nfx ? "" : " no effect", r.fuel_base_g, r.effect_pct, r.meas_g);
  }
  rc = CLI_OK;
done:
  cli_strs_free(&set);
  return rc;
}
