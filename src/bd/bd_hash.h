/* bd_hash.h: a small open-addressing hash table of names to indices (linear-time loading). */
#ifndef BD_HASH_H
#define BD_HASH_H

#include <stddef.h>

/* Names (borrowed: the caller keeps them alive and unchanged) to non-negative int values.
 * Zero-initialise (or bd_hash_init) before use; bd_hash_free releases the table only. */
typedef struct bd_hash {
  const char **key;  /* cap slots; NULL marks an empty one */
  int *val;          /* the value of each occupied slot */
  size_t cap;        /* slots: 0 or a power of two, at most half full */
  size_t n;          /* names in the table */
} bd_hash;

void bd_hash_init(bd_hash *h);
void bd_hash_free(bd_hash *h); /* accepts NULL and a table never added to */

/* Add name -> val (val >= 0) unless name is present. Returns 0 when added, 1 when name was
 * already there (its value in *old when old is not NULL; the table is unchanged), -1 when
 * out of memory. */
int bd_hash_add(bd_hash *h, const char *name, int val, int *old);

/* The value of name, or -1 when absent. */
int bd_hash_find(const bd_hash *h, const char *name);

#endif
