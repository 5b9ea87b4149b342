/* cmd_dot.c: `alphasim dot`: draw a diagram (subsystems as clusters) with Graphviz. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bd_dot.h"
#include "blocks.h"
#include "cli.h"

static const char dot_help[] =
    "usage: alphasim dot MODEL.xml -o OUT.svg|png|pdf|dot [--flat] [--set NAME=VALUE]...\n"
    "Draw a diagram with Graphviz, left to right: one box per block (name, type, input ports\n"
    "on the left, outputs on the right), coloured by category; wires attach to the named\n"
    "ports and carry the width of vector signals; each subsystem instance is a labelled\n"
    "cluster (with its definition file).\n\n"
    "The format follows the extension of OUT: .svg, .png, .pdf, or .dot/.gv for the DOT text\n"
    "before layout (deterministic; 'dot -Tsvg OUT.dot' draws it). The file is written\n"
    "atomically: on any error nothing is left behind; never over a file the diagram reads.\n\n"
    "A diagram that loads but does not compile is still drawn: the blocks of an algebraic\n"
    "loop are outlined in red (and the wires that close it), unconnected inputs are red\n"
    "ports. The picture is written, then the error is printed and the exit status is 2.\n"
    "Effect blocks (category 'effect', added by 'alphasim diagnose') have a thick orange\n"
    "border and an orange fill.\n"
    "A diagram that cannot be loaded at all (malformed XML, an unknown block type or\n"
    "parameter, a wire to an unknown block) writes nothing: error and exit status 2.\n\n"
    "  -o, --output FILE      the picture (required)\n"
    "      --flat             no clusters; block labels carry the full path\n"
    "      --depth N          subsystems nested deeper than N drawn as one box each (with\n"
    "                         its file and block count; wires into it end at the box): 1\n"
    "                         shows a vehicle's subsystems as boxes, 2 opens them one level\n"
    "  -s, --set NAME=VALUE   override a top-level <param> (as for 'alphasim run')\n"
    "  -h, --help             this text\n\n"
    "Exit status: 0 drawn, 2 an error (usage, load, a picture that cannot be written, or a\n"
    "drawn diagram that does not compile).\n";

int cmd_dot(int argc, char **argv) {
  static const struct option lo[] = {{"output", required_argument, NULL, 'o'},
                                     {"flat", no_argument, NULL, 'f'},
                                     {"depth", required_argument, NULL, 'd'},
                                     {"set", required_argument, NULL, 's'},
                                     {"help", no_argument, NULL, 'h'},
                                     {NULL, 0, NULL, 0}};
  const char *out = NULL, *model = NULL;
  bd_dot_opts dopt = {0};
  cli_strs set = {0};
  int rc = CLI_ERROR;
  bd_model *m = NULL;
  optind = 1;
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, "o:s:d:h", lo, NULL)) != -1) {
    switch (c) {
      case 'o': out = optarg; break;
      case 'f': dopt.flat = 1; break;
      case 'd': {
        char *end;
        const long v = strtol(optarg, &end, 10);
        if (end == optarg || *end || v < 1 || v > 64) {
          rc = cli_usage_error("dot", "--depth '%s' is not a whole number from 1 to 64", optarg);
          goto done;
        }
        dopt.depth = (int)v;
        break;
      }
      case 's':
        if (cli_strs_add(&set, optarg)) {
          fprintf(stderr, "alphasim: out of memory\n");
          goto done;
        }
        break;
      case 'h': fputs(dot_help, stdout); rc = CLI_OK; goto done;
      default:
        rc = optopt && optopt != '?' && strchr("os", optopt)
                 ? cli_usage_error("dot", "option '-%c' needs an argument", optopt)
                 : cli_usage_error("dot", "unknown option '%s'", argv[optind - 1]);
        goto done;
    }
  }
  if (optind >= argc) {
    rc = cli_usage_error("dot", "missing MODEL.xml");
    goto done;
  }
  model = argv[optind++];
  if (optind < argc) {
    rc = cli_usage_error("dot", "unexpected argument '%s'", argv[optind]);
    goto done;
  }
  if (!out) {
    rc = cli_usage_error("dot", "missing -o OUT.svg|png|pdf|dot");
    goto done;
  }
  if (!bd_dot_format_of(out)) {
    rc = cli_usage_error("dot", "'%s': the output name must end in %s", out,
                         bd_dot_extensions());
    goto done;
  }
  bd_opts o = {0};
  o.registry = bk_registry;
  o.set = set.v;
  o.nset = set.n;
  o.keep_on_error = 1; /* draw diagrams with algebraic loops or open inputs */
  bd_err e = {0};
  m = bd_model_load(model, &o, &e);
  if (!m) {
    rc = cli_error(&e);
    goto done;
  }
  bd_err de = {0};
  if (bd_dot_write(m, out, &dopt, &de)) {
    rc = cli_error(&de);
    if (e.set) cli_error(&e); /* the load error too: it may explain what went wrong */
    goto done;
  }
  /* drawn; a model that does not compile is still an error (after the picture) */
  rc = bd_model_ok(m) ? CLI_OK : cli_error(&e);
done:
  bd_model_free(m);
  cli_strs_free(&set);
  return rc;
}
