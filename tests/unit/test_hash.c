/* test_hash.c: the name hash (bd_hash): add, find, duplicates, growth, free. */
#include <stdio.h>

#include "bd_hash.h"
#include "testlib.h"

int main(void) {
  bd_hash h;
  bd_hash_init(&h);
  CHECK(bd_hash_find(&h, "a") == -1); /* an empty table */
  int old = -1;
  CHECK(bd_hash_add(&h, "a", 0, &old) == 0);
  CHECK(bd_hash_add(&h, "b", 7, NULL) == 0);
  CHECK(bd_hash_add(&h, "a", 3, &old) == 1 && old == 0); /* the first value stays */
  CHECK(bd_hash_find(&h, "a") == 0 && bd_hash_find(&h, "b") == 7);
  CHECK(bd_hash_find(&h, "c") == -1 && bd_hash_find(&h, "") == -1);
  CHECK(h.n == 2);
  bd_hash_free(&h);
  CHECK(h.cap == 0 && h.n == 0 && bd_hash_find(&h, "a") == -1);
  bd_hash_free(NULL);

  /* many names: the table grows and keeps every one (keys are borrowed, so they live here) */
  enum { N = 100000 };
  static char names[N][12];
  for (int i = 0; i < N; i++) snprintf(names[i], sizeof names[i], "p%d", i);
  int bad = 0;
  for (int i = 0; i < N; i++) bad += bd_hash_add(&h, names[i], i, NULL) != 0;
  CHECK(bad == 0 && h.n == N && 2 * h.n <= h.cap);
  bad = 0;
  for (int i = 0; i < N; i++) bad += bd_hash_find(&h, names[i]) != i;
  CHECK(bad == 0);
  CHECK(bd_hash_find(&h, "p100000") == -1);
  bad = 0;
  for (int i = 0; i < N; i += 97) bad += bd_hash_add(&h, names[i], 0, &old) != 1 || old != i;
  CHECK(bad == 0);
  bd_hash_free(&h);
  return tl_done("test_hash");
}
