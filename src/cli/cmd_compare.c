/* cmd_compare.c: `alphasim compare`: check a result log against a reference time series. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "bd_compare.h"
#include "cli.h"
#include "pr_json.h"

#define STR_(x) #x
#define STR(x) STR_(x)

static const char compare_help[] =
    "usage: alphasim compare RESULT.csv REFERENCE.csv [options]\n"
    "       alphasim compare RESULT.json REFERENCE.json [options]\n"
    "Compare a result log (e.g. from 'alphasim run') with a reference time series, signal by\n"
    "signal, and print the worst deviation of each; or two JSON results (e.g. of 'alphasim\n"
    "test --json', one kept from before), number by number.\n\n"
    "  -a, --abstol A         default absolute tolerance, in each reference column's unit\n"
    "                         (default " STR(BD_COMPARE_ABSTOL) ")\n"
    "  -r, --reltol R         default relative tolerance (default " STR(BD_COMPARE_RELTOL) ")\n"
    "  -t, --tol FILE         tolerance file; may be repeated (later files override earlier)\n"
    "  -s, --signals PATTERN  compare only reference signals matching PATTERN ('*', '?');\n"
    "                         may be repeated\n"
    "  -q, --quiet            print only the failing signals and the summary\n"
    "  -h, --help             this text\n\n"
    "Signals match by name without the unit and are compared in SI (a result in m/s matches a\n"
    "reference in mph); deviations are shown in the reference column's unit. The reference's\n"
    "time column is the grid: the result is interpolated linearly at each reference time. A\n"
    "point passes when |result - ref| <= abstol + reltol*|ref|. Reference times outside the\n"
    "result's time range fail the comparison (there is no extrapolation); signals missing from\n"
    "the result fail; signals only in the result are listed as not compared.\n\n"
    "Tolerance file: one rule a line, 'PATTERN ABSTOL RELTOL' (e.g. 'engine/* 1e-3 1e-4'):\n"
    "PATTERN is a glob on the signal name without its unit, ABSTOL is in the reference column's\n"
    "unit; the last matching line wins, signals no line matches get -a/-r; '#' starts a comment.\n\n"
    "JSON: every number (and null) of REFERENCE.json is compared with the one at the same path\n"
    "of RESULT.json ('tests.hwfet.weighted.co2_g_per_mi', 'tests.ftp.phases[0].fuel_g'); the\n"
    "tolerance patterns and --signals globs match those paths; strings and booleans (names,\n"
    "the provenance's paths and fingerprints) are not compared; a number missing from the\n"
    "result fails.\n\n"
    "Exit status: 0 every signal passes, 1 some signal fails, 2 an error (unreadable or bad\n"
    "file, bad option).\n";

static int parse_tol_arg(const char *opt, const char *s, double *v) {
  char *end;
  *v = strtod(s, &end);
  if (end == s || *end || !isfinite(*v) || *v < 0)
    return cli_usage_error("compare", "%s '%s' is not a finite number >= 0", opt, s);
  return 0;
}

/* A name ending in .json (any case). */
static int is_json(const char *path) {
  const char *dot = strrchr(path, '.');
  return dot && !strcasecmp(dot, ".json");
}

/* compare A.json B.json: the reference's leaves (those --signals selects) against the result's. */
static int compare_json(const char *result, const char *reference, const bd_compare_tol *tol,
                        const cli_strs *sigs, int quiet) {
  bd_err e = {0};
  pr_json *a = pr_json_read(result, &e), *b = a ? pr_json_read(reference, &e) : NULL;
  int rc;
  if (!a || !b) {
    rc = cli_error(&e);
  } else {
    if (sigs->n) { /* keep the selected reference leaves */
      int k = 0;
      for (int i = 0; i < b->n; i++) {
        int hit = 0;
        for (int s = 0; s < sigs->n && !hit; s++) hit = bd_compare_glob(sigs->v[s], b->leaf[i].path);
        if (hit) b->leaf[k++] = b->leaf[i];
        else free(b->leaf[i].path);
      }
      b->n = k;
    }
    const int nfail = pr_json_compare(stdout, a, b, tol, quiet, sigs->n == 0);
    rc = fflush(stdout) != 0 ? CLI_ERROR : nfail ? CLI_FAIL : CLI_OK;
  }
  pr_json_free(a);
  pr_json_free(b);
  return rc;
}

int cmd_compare(int argc, char **argv) {
  static const struct option lo[] = {
      {"abstol", required_argument, NULL, 'a'}, {"reltol", required_argument, NULL, 'r'},
      {"tol", required_argument, NULL, 't'},    {"signals", required_argument, NULL, 's'},
      {"quiet", no_argument, NULL, 'q'},        {"help", no_argument, NULL, 'h'},
      {NULL, 0, NULL, 0}};
  double abstol = BD_COMPARE_ABSTOL, reltol = BD_COMPARE_RELTOL;
  cli_strs tols = {0}, sigs = {0};
  bd_compare_tol *tol = NULL;
  bd_compare *c = NULL;
  int quiet = 0, rc = CLI_ERROR, ch;
  optind = 1;
  opterr = 0;
  while ((ch = getopt_long(argc, argv, ":a:r:t:s:qh", lo, NULL)) != -1) {
    switch (ch) {
      case 'a':
        if (parse_tol_arg("--abstol", optarg, &abstol)) goto out;
        break;
      case 'r':
        if (parse_tol_arg("--reltol", optarg, &reltol)) goto out;
        break;
      case 't':
      case 's':
        if (cli_strs_add(ch == 't' ? &tols : &sigs, optarg)) {
          fprintf(stderr, "alphasim compare: out of memory\n");
          goto out;
        }
        break;
      case 'q': quiet = 1; break;
      case 'h':
        fputs(compare_help, stdout);
        rc = CLI_OK;
        goto out;
      case ':':
        cli_usage_error("compare", "option '%s' needs a value", argv[optind - 1]);
        goto out;
      default:
        if (optopt)
          cli_usage_error("compare", "unknown option '-%c'", optopt);
        else
          cli_usage_error("compare", "unknown option '%s'", argv[optind - 1]);
        goto out;
    }
  }
  if (argc - optind < 2) {
    cli_usage_error("compare", "need RESULT.csv and REFERENCE.csv");
    goto out;
  }
  if (argc - optind > 2) {
    cli_usage_error("compare", "unexpected argument '%s'", argv[optind + 2]);
    goto out;
  }
  const char *result = argv[optind], *reference = argv[optind + 1];
  const int ja = is_json(result), jb = is_json(reference);
  if (ja != jb) {
    cli_usage_error("compare", "compare two CSV logs or two JSON results, not one of each");
    goto out;
  }

  bd_err e = {0};
  tol = bd_compare_tol_new(abstol, reltol);
  if (!tol) {
    fprintf(stderr, "alphasim compare: out of memory\n");
    goto out;
  }
  for (int i = 0; i < tols.n; i++)
    if (bd_compare_tol_read(tol, tols.v[i], &e)) {
      rc = cli_error(&e);
      goto out;
    }
  if (ja) {
    rc = compare_json(result, reference, tol, &sigs, quiet);
    goto out;
  }
  bd_compare_opts o = {.tol = tol, .signals = sigs.v, .nsignals = sigs.n};
  c = bd_compare_files(result, reference, &o, &e);
  if (!c) {
    rc = cli_error(&e);
    goto out;
  }
  if (!sigs.n) /* a rule that matches nothing is probably a misspelt signal name */
    for (int i = 0; i < tol->nrule; i++)
      if (!bd_compare_rule_used(c, &tol->rule[i]))
        fprintf(stderr, "%s:%d: warning: pattern '%s' matches no signal of %s\n",
                tol->rule[i].file, tol->rule[i].line, tol->rule[i].pattern, reference);
  bd_compare_print(stdout, c, quiet ? BD_COMPARE_PRINT_FAILED : 0);
  if (fflush(stdout) != 0) {
    fprintf(stderr, "alphasim compare: writing the report failed\n");
    goto out;
  }
  rc = c->pass ? CLI_OK : CLI_FAIL;
out:
  bd_compare_free(c);
  bd_compare_tol_free(tol);
  cli_strs_free(&tols);
  cli_strs_free(&sigs);
  return rc;
}
