/* fuzz_units.c: libFuzzer harness: the input as a unit expression (bd_unit_parse, SI name) and
 * as a CSV column header (bd_unit_from_header). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "bd_units.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  char *name = malloc(size + 1);
  if (!text || !name) goto done;
  memcpy(text, data, size);
  text[size] = '\0';
  bd_unit u, h;
  char si[128];
  if (bd_unit_parse(text, &u) == 0) {
    bd_unit_si_name(&u, si, (int)sizeof si);
    (void)bd_unit_to_si(&u, 1.0);
    (void)bd_unit_same_dim(&u, &u);
  }
  int has_unit = 0;
  if (bd_unit_from_header(text, name, (int)size + 1, &h, &has_unit) == 0 && has_unit)
    bd_unit_si_name(&h, si, (int)sizeof si);
done:
  free(text);
  free(name);
  return 0;
}
