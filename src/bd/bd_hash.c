/* bd_hash.c: open-addressing (linear probing) hash of names to indices, FNV-1a hashed. */
#include "bd_hash.h"

#include <assert.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static size_t hash_name(const char *s) {
  uint64_t h = 14695981039346656037u; /* FNV-1a, 64 bit */
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211u;
  return (size_t)h;
}

void bd_hash_init(bd_hash *h) { memset(h, 0, sizeof *h); }

void bd_hash_free(bd_hash *h) {
  if (!h) return;
  free(h->key);
  free(h->val);
  bd_hash_init(h);
}

/* The slot holding name, or the empty slot where it would go (cap > 0). */
static size_t slot_of(const bd_hash *h, const char *name) {
  size_t mask = h->cap - 1, i = hash_name(name) & mask;
  while (h->key[i] && strcmp(h->key[i], name)) i = (i + 1) & mask;
  return i;
}

static int grow(bd_hash *h) {
  size_t nc = h->cap ? 2 * h->cap : 16;
  if (nc > SIZE_MAX / sizeof(char *)) return -1;
  bd_hash t = {calloc(nc, sizeof(char *)), malloc(nc * sizeof(int)), nc, h->n};
  if (!t.key || !t.val) {
    free(t.key);
    free(t.val);
    return -1;
  }
  for (size_t i = 0; i < h->cap; i++) {
    if (!h->key[i]) continue;
    size_t j = slot_of(&t, h->key[i]);
    t.key[j] = h->key[i];
    t.val[j] = h->val[i];
  }
  free(h->key);
  free(h->val);
  *h = t;
  return 0;
}

int bd_hash_add(bd_hash *h, const char *name, int val, int *old) {
  assert(name && val >= 0);
  if (2 * (h->n + 1) > h->cap && grow(h)) return -1;
  size_t i = slot_of(h, name);
  if (h->key[i]) {
    if (old) *old = h->val[i];
    return 1;
  }
  h->key[i] = name;
  h->val[i] = val;
  h->n++;
  return 0;
}

int bd_hash_find(const bd_hash *h, const char *name) {
  if (!h->cap) return -1;
  size_t i = slot_of(h, name);
  return h->key[i] ? h->val[i] : -1;
}
