/* fuzz_netlist.c: libFuzzer harness: the input as a diagram's XML text, loaded, flattened and
 * compiled (bd_model_load with bd_opts.text), not run. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "bd.h"
#include "blocks.h"

/* The name of the diagram: an existing file (the loader resolves it), whose directory is the
 * base of relative paths in the text; FUZZ_NETLIST_PATH (tests/fuzz/fuzz.sh sets it to
 * diagrams/vehicles/camry_2018.xml, so the seeds find their subsystems and data), else this
 * source file. */
static const char *diagram_path(void) {
  const char *p = getenv("FUZZ_NETLIST_PATH");
  return p && *p ? p : __FILE__;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  bd_opts o = {0};
  o.registry = bk_registry;
  o.text = (const char *)data; /* exactly size bytes: no NUL after them */
  o.text_len = size;
  o.keep_on_error = (size & 1) != 0; /* both paths: partial models for drawing too */
  bd_err e = {0};
  bd_model *m = bd_model_load(diagram_path(), &o, &e);
  if (e.set && getenv("FUZZ_VERBOSE")) fprintf(stderr, "%s\n", e.msg); /* to see a seed's fate */
  if (m) { /* inspection of what loaded */
    bd_stats s;
    bd_model_stats(m, &s);
    for (int i = 0; i < bd_model_nblocks(m); i++) (void)bd_model_block(m, i);
  }
  bd_model_free(m);
  return 0;
}
