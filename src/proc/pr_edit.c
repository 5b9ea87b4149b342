/* pr_edit.c: edit a copy of a diagram with libxml2 tree operations, keeping comments and layout. */
#include "pr_edit.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/tree.h>
#include <libxml/xmlsave.h>

#include "bd_netlist.h"
#include "bd_out.h"

#define DEFAULT_INDENT "  "   /* root children's indentation when the file shows none */
#define UNIQUE_MAX 99999      /* pr_edit_unique_name tries stem_2 .. stem_UNIQUE_MAX */

struct pr_edit {
  xmlDocPtr doc;        /* the tree, with whitespace text nodes and comments */
  char *path;           /* as opened (for messages) */
  char *dir_real;       /* realpath of the directory path is in (relative paths resolve here) */
  dev_t dev;            /* identity of the opened file (stat, symlinks followed) */
  ino_t ino;
  char *prolog;         /* the bytes before the root element, as written (NULL: not found) */
  size_t nprolog;
  char *indent;         /* indentation of the root's children */
  char *indent2;        /* indentation of a root block's children */
  xmlNodePtr root;      /* the <diagram> element */
  xmlNodePtr anchor;    /* insertion point: the whitespace text node before </diagram> (made
                           at the first insertion when the root does not end with one) */
};

/* ---- small helpers -------------------------------------------------------------------------- */

static const xmlChar *X(const char *s) { return (const xmlChar *)s; }

static int is_elem(xmlNodePtr n, const char *name) {
  return n && n->type == XML_ELEMENT_NODE && !strcmp((const char *)n->name, name);
}

static int is_ws(const xmlChar *s) {
  for (; s && *s; s++)
    if (*s != ' ' && *s != '\t' && *s != '\n' && *s != '\r') return 0;
  return 1;
}

/* A whitespace-only text node. */
static int ws_text(xmlNodePtr n) { return n && n->type == XML_TEXT_NODE && is_ws(n->content); }

/* The text after the last newline of a whitespace text node containing one, else NULL. */
static const char *after_newline(xmlNodePtr n) {
  if (!ws_text(n) || !n->content) return NULL;
  const char *nl = strrchr((const char *)n->content, '\n');
  return nl ? nl + 1 : NULL;
}

/* 0 when n has the attribute name with the value s. */
static int prop_is(xmlNodePtr n, const char *name, const char *s) {
  xmlChar *v = xmlGetProp(n, X(name));
  int r = v ? strcmp((const char *)v, s) : 1;
  xmlFree(v);
  return r;
}

/* malloc'd copy of an attribute (NULL if absent). */
static char *prop(xmlNodePtr n, const char *name) {
  xmlChar *v = xmlGetProp(n, X(name));
  if (!v) return NULL;
  char *r = strdup((const char *)v);
  xmlFree(v);
  return r;
}

static int line_of(xmlNodePtr n) { return n ? (int)xmlGetLineNo(n) : 0; }

/* " on line N" for parsed elements, " (added by this edit)" for new ones. */
static void where(xmlNodePtr n, char *buf, size_t size) {
  int l = line_of(n);
  if (l > 0)
    snprintf(buf, size, " on line %d", l);
  else
    snprintf(buf, size, " (added by this edit)");
}

/* Text usable in an attribute value or a comment: valid UTF-8, no control characters (a
 * comment may hold '\n' and '\t'); comments also without "--" and not ending in '-'. */
static int check_text(const pr_edit *ed, const char *what, const char *s, int comment,
                      bd_err *e) {
  if (!s || !*s) return bd_err_set(e, ed->path, 0, "edit: %s is empty", what);
  if (!xmlCheckUTF8(X(s))) return bd_err_set(e, ed->path, 0, "edit: %s is not UTF-8", what);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++)
    if (*p < 0x20 && !(comment && (*p == '\n' || *p == '\t')))
      return bd_err_set(e, ed->path, 0, "edit: %s contains a control character", what);
  if (comment && (strstr(s, "--") || s[strlen(s) - 1] == '-'))
    return bd_err_set(e, ed->path, 0, "edit: a comment cannot contain \"--\" or end with '-'");
  return 0;
}

static int check_name(const pr_edit *ed, const char *what, const char *s, bd_err *e) {
  if (!s || !*s) return bd_err_set(e, ed->path, 0, "edit: %s is empty", what);
  if (!bd_nl_valid_name(s))
    return bd_err_set(e, ed->path, 0,
                      "edit: %s '%s' is not a valid name (letters, digits, '_' and '-' only)",
                      what, s);
  return 0;
}

/* The root element named name among block, subsystem, inport, outport (and param when
 * params is set), or NULL. */
static xmlNodePtr root_named(const pr_edit *ed, const char *name, int params) {
  for (xmlNodePtr n = ed->root->children; n; n = n->next) {
    if (!(is_elem(n, "block") || is_elem(n, "subsystem") || is_elem(n, "inport") ||
          is_elem(n, "outport") || (params && is_elem(n, "param"))))
      continue;
    if (!prop_is(n, "name", name)) return n;
  }
  return NULL;
}

static xmlNodePtr root_param(const pr_edit *ed, const char *name) {
  for (xmlNodePtr n = ed->root->children; n; n = n->next)
    if (is_elem(n, "param") && !prop_is(n, "name", name)) return n;
  return NULL;
}

/* ---- building nodes ------------------------------------------------------------------------- */

static xmlNodePtr new_elem(pr_edit *ed, const char *name) {
  return xmlNewDocNode(ed->doc, NULL, X(name), NULL);
}

/* Set attributes in order (NULL values skipped); -1 out of memory. */
static int set_props(xmlNodePtr n, const char *const *kv, int npairs) {
  for (int i = 0; i < npairs; i++)
    if (kv[2 * i + 1] && !xmlSetProp(n, X(kv[2 * i]), X(kv[2 * i + 1]))) return -1;
  return 0;
}

/* The insertion anchor, made on first use when the root does not end with a line break
 * (`...<log/></diagram>` gets one before </diagram>). */
static int need_anchor(pr_edit *ed) {
  if (ed->anchor) return 0;
  xmlNodePtr t = xmlNewDocText(ed->doc, X("\n"));
  if (!t) return -1;
  if (!xmlAddChild(ed->root, t)) {
    xmlFreeNode(t);
    return -1;
  }
  /* xmlAddChild merges into a trailing text node: the anchor is whatever ends the root now */
  ed->anchor = ed->root->last;
  return 0;
}

/* Insert node at the insertion point, on a new line indented like the root's children (after
 * a blank line when blank is set). The node first, then its leading whitespace, so libxml2
 * never merges the new text into the anchor. -1 (node not linked) when out of memory. */
static int insert(pr_edit *ed, xmlNodePtr node, int blank) {
  if (need_anchor(ed)) return -1;
  char *sep = NULL;
  if (asprintf(&sep, "%s\n%s", blank ? "\n" : "", ed->indent) < 0) return -1;
  xmlNodePtr t = xmlNewDocText(ed->doc, X(sep));
  free(sep);
  if (!t) return -1;
  if (!xmlAddPrevSibling(ed->anchor, node)) {
    xmlFreeNode(t);
    return -1;
  }
  if (!xmlAddPrevSibling(node, t)) {
    xmlFreeNode(t);
    xmlUnlinkNode(node);
    return -1;
  }
  return 0;
}

/* Remove a node added by insert() (with the whitespace before it), for error paths. */
static void uninsert(xmlNodePtr node) {
  if (!node) return;
  xmlNodePtr t = node->prev;
  xmlUnlinkNode(node);
  xmlFreeNode(node);
  if (t && t->type == XML_TEXT_NODE) {
    xmlUnlinkNode(t);
    xmlFreeNode(t);
  }
}

/* <!-- text --> with continuation lines aligned under the first; malloc'd comment body. */
static char *comment_body(const pr_edit *ed, const char *text) {
  size_t lines = 1;
  for (const char *p = text; *p; p++) lines += *p == '\n';
  size_t cont = strlen(ed->indent) + 5; /* "<!-- " */
  char *b = malloc(strlen(text) + lines * (cont + 1) + 3);
  if (!b) return NULL;
  char *o = b;
  *o++ = ' ';
  for (const char *p = text; *p; p++) {
    *o++ = *p;
    if (*p == '\n') {
      memcpy(o, ed->indent, strlen(ed->indent));
      o += strlen(ed->indent);
      memset(o, ' ', 5);
      o += 5;
    }
  }
  *o++ = ' ';
  *o = '\0';
  return b;
}

static xmlNodePtr new_comment(pr_edit *ed, const char *text) {
  char *body = comment_body(ed, text);
  if (!body) return NULL;
  xmlNodePtr c = xmlNewDocComment(ed->doc, X(body));
  free(body);
  return c;
}

/* Put comment c on the same line after node n (one space between). */
static int trail(pr_edit *ed, xmlNodePtr n, xmlNodePtr c) {
  xmlNodePtr sp = xmlNewDocText(ed->doc, X(" "));
  if (!sp) return -1;
  if (!xmlAddNextSibling(n, c)) {
    xmlFreeNode(sp);
    return -1;
  }
  if (!xmlAddPrevSibling(c, sp)) {
    xmlFreeNode(sp);
    return -1;
  }
  return 0;
}

/* ---- open / free ---------------------------------------------------------------------------- */

/* The offset of the root element's '<' in the raw text (after the XML declaration, comments,
 * processing instructions and whitespace), or -1. */
static long root_offset(const char *raw, size_t n) {
  size_t i = 0;
  if (n >= 3 && !memcmp(raw, "\xef\xbb\xbf", 3)) i = 3; /* UTF-8 byte order mark */
  for (;;) {
    while (i < n && (raw[i] == ' ' || raw[i] == '\t' || raw[i] == '\n' || raw[i] == '\r')) i++;
    if (i + 1 < n && raw[i] == '<' && raw[i + 1] == '?') {
      const char *end = strstr(raw + i + 2, "?>");
      if (!end) return -1;
      i = (size_t)(end - raw) + 2;
    } else if (i + 3 < n && !strncmp(raw + i, "<!--", 4)) {
      const char *end = strstr(raw + i + 4, "-->");
      if (!end) return -1;
      i = (size_t)(end - raw) + 3;
    } else {
      break;
    }
  }
  if (i >= n || raw[i] != '<' || (i + 1 < n && raw[i + 1] == '!')) return -1;
  return (long)i;
}

/* The directory part of path ("." when none, "/" for "/x"); malloc'd. */
static char *dir_of(const char *path) {
  const char *slash = strrchr(path, '/');
  if (!slash) return strdup(".");
  if (slash == path) return strdup("/");
  return strndup(path, (size_t)(slash - path));
}

/* Indentation of the root's children and of a block's children, and the insertion anchor. */
static int find_layout(pr_edit *ed) {
  xmlNodePtr root = ed->root;
  const char *ind = NULL;
  for (xmlNodePtr n = root->children; n && !ind; n = n->next)
    if (n->next && (n->next->type == XML_ELEMENT_NODE || n->next->type == XML_COMMENT_NODE))
      ind = after_newline(n);
  ed->indent = strdup(ind ? ind : DEFAULT_INDENT);
  const char *ind2 = NULL;
  for (xmlNodePtr n = root->children; n && !ind2; n = n->next) {
    if (!is_elem(n, "block") && !is_elem(n, "subsystem")) continue;
    for (xmlNodePtr c = n->children; c && !ind2; c = c->next)
      if (c->next && c->next->type == XML_ELEMENT_NODE) ind2 = after_newline(c);
  }
  if (ind2)
    ed->indent2 = strdup(ind2);
  else if (ed->indent && asprintf(&ed->indent2, "%s%s", ed->indent, ed->indent) < 0)
    ed->indent2 = NULL;
  if (!ed->indent || !ed->indent2) return -1;
  /* the anchor: the whitespace text before </diagram>, if it ends the line before it */
  if (root->last && after_newline(root->last)) ed->anchor = root->last;
  return 0;
}

pr_edit *pr_edit_open(const char *path, bd_err *e) {
  assert(path);
  pr_edit *ed = calloc(1, sizeof *ed);
  if (!ed) {
    bd_err_set(e, path, 0, "out of memory");
    return NULL;
  }
  char *raw = NULL;
  size_t nraw = 0;
  ed->doc = bd_xml_read_keep(path, &raw, &nraw, e);
  if (!ed->doc) goto fail;
  ed->path = strdup(path);
  if (!ed->path) goto oom;
  ed->root = xmlDocGetRootElement(ed->doc);
  if (!is_elem(ed->root, "diagram")) {
    bd_err_set(e, path, line_of(ed->root), "the root element must be <diagram>, not <%s>",
               ed->root ? (const char *)ed->root->name : "(none)");
    goto fail;
  }
  struct stat st;
  if (stat(path, &st) != 0) {
    bd_err_set(e, path, 0, "cannot open: %s", strerror(errno));
    goto fail;
  }
  ed->dev = st.st_dev;
  ed->ino = st.st_ino;
  char *dir = dir_of(path);
  if (!dir) goto oom;
  ed->dir_real = realpath(dir, NULL);
  free(dir);
  if (!ed->dir_real) {
    bd_err_set(e, path, 0, "cannot resolve its directory: %s", strerror(errno));
    goto fail;
  }
  long off = root_offset(raw, nraw);
  if (off >= 0) {
    ed->prolog = malloc((size_t)off + 1);
    if (!ed->prolog) goto oom;
    memcpy(ed->prolog, raw, (size_t)off);
    ed->prolog[off] = '\0';
    ed->nprolog = (size_t)off;
  }
  if (find_layout(ed)) goto oom;
  free(raw);
  return ed;
oom:
  bd_err_set(e, path, 0, "out of memory");
fail:
  free(raw);
  pr_edit_free(ed);
  return NULL;
}

void pr_edit_free(pr_edit *ed) {
  if (!ed) return;
  if (ed->doc) xmlFreeDoc(ed->doc);
  free(ed->path);
  free(ed->dir_real);
  free(ed->prolog);
  free(ed->indent);
  free(ed->indent2);
  free(ed);
}

/* ---- additions ------------------------------------------------------------------------------ */

int pr_edit_unique_name(pr_edit *ed, const char *stem, char *buf, size_t n) {
  assert(ed && buf);
  if (!stem || !bd_nl_valid_name(stem)) return -1;
  for (int k = 1; k <= UNIQUE_MAX; k++) {
    int l = k == 1 ? snprintf(buf, n, "%s", stem) : snprintf(buf, n, "%s_%d", stem, k);
    if (l < 0 || (size_t)l >= n) return -1;
    if (!root_named(ed, buf, 1)) return 0;
  }
  return -1;
}

int pr_edit_comment(pr_edit *ed, const char *text, bd_err *e) {
  assert(ed);
  if (check_text(ed, "comment", text, 1, e)) return -1;
  xmlNodePtr c = new_comment(ed, text);
  if (!c) return bd_err_set(e, ed->path, 0, "out of memory");
  if (insert(ed, c, 1)) {
    xmlFreeNode(c);
    return bd_err_set(e, ed->path, 0, "out of memory");
  }
  return 0;
}

static xmlNodePtr new_param(pr_edit *ed, const char *name, const char *value, const char *unit) {
  xmlNodePtr p = new_elem(ed, "param");
  const char *kv[] = {"name", name, "value", value, "unit", unit};
  if (p && set_props(p, kv, 3)) {
    xmlFreeNode(p);
    p = NULL;
  }
  return p;
}

/* The last node on n's line: n, or the last of the comments that follow it on that line. */
static xmlNodePtr line_end(xmlNodePtr n) {
  xmlNodePtr last = n;
  for (xmlNodePtr x = n->next; x; x = x->next) {
    if (x->type == XML_COMMENT_NODE) last = x;
    else if (!(ws_text(x) && !strchr((const char *)x->content, '\n'))) break;
  }
  return last;
}

/* Change an existing <param> to value/unit in place. */
static int param_in_place(xmlNodePtr p, const char *value, const char *unit) {
  xmlAttrPtr ref = xmlHasProp(p, X("ref"));
  if (ref && !xmlHasProp(p, X("value"))) xmlNodeSetName((xmlNodePtr)ref, X("value"));
  else if (ref) xmlRemoveProp(ref);
  if (!xmlSetProp(p, X("value"), X(value))) return -1;
  if (unit) {
    if (!xmlSetProp(p, X("unit"), X(unit))) return -1;
  } else {
    xmlUnsetProp(p, X("unit"));
  }
  return 0;
}

int pr_edit_param(pr_edit *ed, const char *name, const char *value, const char *unit,
                  const char *comment, bd_err *e) {
  assert(ed);
  if (check_name(ed, "parameter name", name, e) || check_text(ed, "parameter value", value, 0, e) ||
      (unit && check_text(ed, "unit", unit, 0, e)) ||
      (comment && check_text(ed, "comment", comment, 1, e)))
    return -1;
  xmlNodePtr c = NULL;
  if (comment && !(c = new_comment(ed, comment)))
    return bd_err_set(e, ed->path, 0, "out of memory");
  xmlNodePtr old = root_param(ed, name);
  if (old) {
    /* after the trailing comments on its line */
    if (param_in_place(old, value, unit) || (c && trail(ed, line_end(old), c))) {
      xmlFreeNode(c);
      return bd_err_set(e, ed->path, 0, "out of memory");
    }
    return 0;
  }
  xmlNodePtr p = new_param(ed, name, value, unit);
  if (!p || insert(ed, p, 0)) {
    xmlFreeNode(p);
    xmlFreeNode(c);
    return bd_err_set(e, ed->path, 0, "out of memory");
  }
  if (c && trail(ed, p, c)) {
    xmlFreeNode(c);
    uninsert(p);
    return bd_err_set(e, ed->path, 0, "out of memory");
  }
  return 0;
}

/* Append child to parent on a new line with indentation ind. */
static int add_child_line(pr_edit *ed, xmlNodePtr parent, xmlNodePtr child, const char *ind) {
  char *sep = NULL;
  if (asprintf(&sep, "\n%s", ind) < 0) return -1;
  xmlNodePtr t = xmlNewDocText(ed->doc, X(sep));
  free(sep);
  if (!t || !xmlAddChild(parent, t)) {
    xmlFreeNode(t);
    return -1;
  }
  if (child && !xmlAddChild(parent, child)) return -1;
  return 0;
}

/* A new <block> element (not inserted). */
static xmlNodePtr new_block(pr_edit *ed, const char *name, const char *type,
                            const char *const *pnames, const char *const *pvalues,
                            const char *const *punits) {
  xmlNodePtr b = new_elem(ed, "block");
  const char *kv[] = {"name", name, "type", type};
  if (!b || set_props(b, kv, 2)) goto fail;
  int np = 0;
  for (; pnames && pnames[np]; np++) {
    xmlNodePtr p = new_param(ed, pnames[np], pvalues[np], punits ? punits[np] : NULL);
    if (!p) goto fail;
    if (add_child_line(ed, b, p, ed->indent2)) {
      xmlFreeNode(p);
      goto fail;
    }
  }
  /* the closing tag lines up with the block's own indentation */
  if (np && add_child_line(ed, b, NULL, ed->indent)) goto fail;
  return b;
fail:
  xmlFreeNode(b);
  return NULL;
}

int pr_edit_block(pr_edit *ed, const char *name, const char *type, const char *const *pnames,
                  const char *const *pvalues, const char *const *punits, bd_err *e) {
  assert(ed);
  if (check_name(ed, "block name", name, e) || check_name(ed, "block type", type, e)) return -1;
  char at[64];
  xmlNodePtr taken = root_named(ed, name, 0);
  if (taken) {
    where(taken, at, sizeof at);
    return bd_err_set(e, ed->path, 0, "edit: block name '%s' is already used by a <%s>%s", name,
                      (const char *)taken->name, at);
  }
  for (int i = 0; pnames && pnames[i]; i++) {
    if (check_name(ed, "parameter name", pnames[i], e)) return -1;
    if (!pvalues || !pvalues[i])
      return bd_err_set(e, ed->path, 0, "edit: block '%s': parameter '%s' has no value", name,
                        pnames[i]);
    char what[96];
    snprintf(what, sizeof what, "value of parameter '%s'", pnames[i]);
    if (check_text(ed, what, pvalues[i], 0, e)) return -1;
    if (punits && punits[i] && check_text(ed, "unit", punits[i], 0, e)) return -1;
    for (int k = 0; k < i; k++)
      if (!strcmp(pnames[k], pnames[i]))
        return bd_err_set(e, ed->path, 0, "edit: block '%s': parameter '%s' given twice", name,
                          pnames[i]);
  }
  xmlNodePtr b = new_block(ed, name, type, pnames, pvalues, punits);
  if (!b || insert(ed, b, 0)) {
    xmlFreeNode(b);
    return bd_err_set(e, ed->path, 0, "out of memory");
  }
  return 0;
}

/* A copy of the whitespace text node t (NULL: none, or not whitespace). */
static xmlNodePtr copy_ws(pr_edit *ed, xmlNodePtr t) {
  return ws_text(t) ? xmlNewDocText(ed->doc, t->content) : NULL;
}

int pr_edit_block_param(pr_edit *ed, const char *block, const char *name, const char *value,
                        const char *unit, bd_err *e) {
  assert(ed);
  if (check_name(ed, "block name", block, e) || check_name(ed, "parameter name", name, e) ||
      check_text(ed, "parameter value", value, 0, e) ||
      (unit && check_text(ed, "unit", unit, 0, e)))
    return -1;
  xmlNodePtr b = root_named(ed, block, 0);
  if (!is_elem(b, "block") && !is_elem(b, "subsystem"))
    return bd_err_set(e, ed->path, 0, "edit: no block or subsystem '%s' at the root", block);
  if (is_elem(b, "subsystem") && !xmlHasProp(b, X("src")))
    return bd_err_set(e, ed->path, line_of(b),
                      "edit: subsystem '%s' is defined inline; its parameters are not settings",
                      block);
  xmlNodePtr last = NULL;
  for (xmlNodePtr c = b->children; c; c = c->next) {
    if (!is_elem(c, "param")) continue;
    if (!prop_is(c, "name", name))
      return param_in_place(c, value, unit) ? bd_err_set(e, ed->path, 0, "out of memory") : 0;
    last = c;
  }
  xmlNodePtr p = new_param(ed, name, value, unit);
  if (!p) return bd_err_set(e, ed->path, 0, "out of memory");
  if (last) { /* after the last param (and its comments), separated from it as it is from
                 the node before it */
    xmlNodePtr sep = copy_ws(ed, last->prev);
    if (!xmlAddNextSibling(line_end(last), p) || (sep && !xmlAddPrevSibling(p, sep))) {
      xmlFreeNode(sep);
      xmlUnlinkNode(p);
      xmlFreeNode(p);
      return bd_err_set(e, ed->path, 0, "out of memory");
    }
    return 0;
  }
  /* the first setting: one per line, the closing tag at the block's indentation */
  xmlNodePtr tail = b->last && ws_text(b->last) ? b->last : NULL;
  int ok;
  if (tail) {
    char *sep = NULL;
    xmlNodePtr t = asprintf(&sep, "\n%s", ed->indent2) < 0 ? NULL : xmlNewDocText(ed->doc, X(sep));
    free(sep);
    ok = t && xmlAddPrevSibling(tail, p) && xmlAddPrevSibling(p, t);
    if (!ok) xmlFreeNode(t);
  } else {
    ok = !add_child_line(ed, b, p, ed->indent2) && !add_child_line(ed, b, NULL, ed->indent);
  }
  if (!ok) {
    xmlUnlinkNode(p);
    xmlFreeNode(p);
    return bd_err_set(e, ed->path, 0, "out of memory");
  }
  return 0;
}

int pr_edit_log(pr_edit *ed, const char *signal, const char *as, const char *unit, bd_err *e) {
  assert(ed);
  if (check_text(ed, "log signal", signal, 0, e) || (as && check_name(ed, "log column", as, e)) ||
      (unit && check_text(ed, "unit", unit, 0, e)))
    return -1;
  for (const char *p = signal; *p; p++)
    if (*p == ' ')
      return bd_err_set(e, ed->path, 0, "edit: log signal '%s' contains a space", signal);
  if (as)
    for (xmlNodePtr n = ed->root->children; n; n = n->next)
      if (is_elem(n, "log") && !prop_is(n, "as", as)) {
        char at[64];
        where(n, at, sizeof at);
        return bd_err_set(e, ed->path, 0, "edit: a <log> already writes the column '%s'%s", as,
                          at);
      }
  xmlNodePtr l = new_elem(ed, "log");
  const char *kv[] = {"signal", signal, "as", as, "unit", unit};
  if (!l || set_props(l, kv, 3) || insert(ed, l, 0)) {
    xmlFreeNode(l);
    return bd_err_set(e, ed->path, 0, "out of memory");
  }
  return 0;
}

/* ---- attach --------------------------------------------------------------------------------- */

/* Split "blk.port" (port may be absent when allow_bare) into blk and port (NUL-terminated
 * copies in the buffers); -1 when the form is wrong. */
static int split_ref(const char *ref, int allow_bare, char *blk, char *port, size_t n) {
  const char *dot = strchr(ref, '.');
  if (!dot) {
    if (!allow_bare || strlen(ref) >= n) return -1;
    strcpy(blk, ref);
    port[0] = '\0';
    return bd_nl_valid_name(blk) ? 0 : -1;
  }
  if (strchr(dot + 1, '.') || (size_t)(dot - ref) >= n || strlen(dot + 1) >= n) return -1;
  memcpy(blk, ref, (size_t)(dot - ref));
  blk[dot - ref] = '\0';
  strcpy(port, dot + 1);
  return bd_nl_valid_name(blk) && bd_nl_valid_name(port) ? 0 : -1;
}

/* The [start, end) of the destination token of wire w that drives to (blk.port): the token
 * equal to it, or a bare "blk"; 0 if found. */
static int find_dest(const char *tos, const char *to, const char *blk, size_t *start,
                     size_t *end) {
  size_t i = 0, n = strlen(tos), lt = strlen(to), lb = strlen(blk);
  while (i < n) {
    while (i < n && strchr(" \t\n\r", tos[i])) i++;
    size_t j = i;
    while (j < n && !strchr(" \t\n\r", tos[j])) j++;
    if (j > i && ((j - i == lt && !strncmp(tos + i, to, lt)) ||
                  (j - i == lb && !strncmp(tos + i, blk, lb)))) {
      *start = i;
      *end = j;
      return 0;
    }
    i = j;
  }
  return -1;
}

static int count_tokens(const char *s) {
  int k = 0;
  for (const char *p = s; *p;) {
    while (*p && strchr(" \t\n\r", *p)) p++;
    if (*p) k++;
    while (*p && !strchr(" \t\n\r", *p)) p++;
  }
  return k;
}

/* Is name PORT_sum or PORT_sum_N? */
static int sum_name_of(const char *name, const char *port) {
  size_t lp = strlen(port);
  if (strncmp(name, port, lp) || strncmp(name + lp, "_sum", 4)) return 0;
  const char *r = name + lp + 4;
  if (!*r) return 1;
  if (*r++ != '_' || !*r) return 0;
  for (; *r; r++)
    if (*r < '0' || *r > '9') return 0;
  return 1;
}

/* If the wire w (driving to, a single destination) comes from a sum block this module inserts
 * for port, its <param name="signs"> element (and *n its length); else NULL. */
static xmlNodePtr our_sum(const pr_edit *ed, xmlNodePtr w, const char *port, int *n) {
  char *from = prop(w, "from");
  char *to = prop(w, "to");
  xmlNodePtr signs = NULL;
  char blk[256], p[256];
  if (!from || !to || count_tokens(to) != 1 || split_ref(from, 1, blk, p, sizeof blk) ||
      (p[0] && strcmp(p, "y")) || !sum_name_of(blk, port))
    goto done;
  xmlNodePtr b = root_named(ed, blk, 0);
  if (!is_elem(b, "block") || prop_is(b, "type", "sum")) goto done;
  for (xmlNodePtr c = b->children; c; c = c->next)
    if (is_elem(c, "param") && !prop_is(c, "name", "signs")) signs = c;
  char *v = signs ? prop(signs, "value") : NULL;
  int ok = v && *v && strspn(v, "+") == strlen(v) && !xmlHasProp(signs, X("ref"));
  if (ok) *n = (int)strlen(v);
  free(v);
  if (!ok) {
    signs = NULL;
    goto done;
  }
  /* its output drives nothing else */
  for (xmlNodePtr x = ed->root->children; x && signs; x = x->next) {
    if (!is_elem(x, "wire") || x == w) continue;
    char *f = prop(x, "from");
    if (f && (!strcmp(f, blk) || (!strncmp(f, blk, strlen(blk)) && f[strlen(blk)] == '.')))
      signs = NULL;
    free(f);
  }
done:
  free(from);
  free(to);
  return signs;
}

static xmlNodePtr new_wire(pr_edit *ed, const char *from, const char *to) {
  xmlNodePtr w = new_elem(ed, "wire");
  const char *kv[] = {"from", from, "to", to};
  if (w && set_props(w, kv, 2)) {
    xmlFreeNode(w);
    w = NULL;
  }
  return w;
}

/* Insert a new wire; the node, or NULL (out of memory, nothing changed). */
static xmlNodePtr add_wire(pr_edit *ed, const char *from, const char *to) {
  xmlNodePtr w = new_wire(ed, from, to);
  if (w && insert(ed, w, 0)) {
    xmlFreeNode(w);
    w = NULL;
  }
  return w;
}

/* `to` is driven by the wire w from our sum block (signs: its <param name="signs">, n signs):
 * one more '+', and from goes to the new input. */
static int extend_sum(pr_edit *ed, xmlNodePtr w, xmlNodePtr signs, int n, const char *from) {
  char *wf = prop(w, "from"), *dest = NULL, *sg = malloc((size_t)n + 2);
  int rc = -1;
  char *dot = wf ? strchr(wf, '.') : NULL;
  if (dot) *dot = '\0'; /* the sum block's name */
  if (!wf || !sg || asprintf(&dest, "%s.u%d", wf, n + 1) < 0) {
    dest = NULL;
    goto done;
  }
  memset(sg, '+', (size_t)n + 1);
  sg[n + 1] = '\0';
  xmlNodePtr nw = add_wire(ed, from, dest);
  if (!nw) goto done;
  if (!xmlSetProp(signs, X("value"), X(sg))) {
    uninsert(nw);
    goto done;
  }
  rc = 0;
done:
  free(wf);
  free(dest);
  free(sg);
  return rc;
}

/* `to` (port tp) is driven by the wire w through its destination token [ts, te) of tos: insert
 * a sum block; the old destination becomes SUM.u1 in place, from -> SUM.u2, SUM.y -> to. */
static int insert_sum(pr_edit *ed, xmlNodePtr w, const char *tos, size_t ts, size_t te,
                      const char *from, const char *to, const char *tp, bd_err *e) {
  char stem[300], sname[256];
  snprintf(stem, sizeof stem, "%s_sum", tp);
  if (pr_edit_unique_name(ed, stem, sname, sizeof sname))
    return bd_err_set(e, ed->path, 0, "edit: attach: no free name for a sum block '%s'", stem);
  static const char *const pn[] = {"signs", NULL};
  static const char *const pv[] = {"++", NULL};
  char *u1 = NULL, *u2 = NULL, *y = NULL, *newto = NULL;
  xmlNodePtr b = NULL, w2 = NULL, w3 = NULL;
  int ok = asprintf(&u1, "%s.u1", sname) >= 0;
  if (!ok) u1 = NULL;
  ok = ok && asprintf(&u2, "%s.u2", sname) >= 0;
  if (!ok) u2 = NULL;
  ok = ok && asprintf(&y, "%s.y", sname) >= 0;
  if (!ok) y = NULL;
  ok = ok && (newto = malloc(strlen(tos) + strlen(u1) + 1)) != NULL;
  if (ok) {
    memcpy(newto, tos, ts);
    strcpy(newto + ts, u1);
    strcat(newto, tos + te);
    b = new_block(ed, sname, "sum", pn, pv, NULL);
    if (b && insert(ed, b, 0)) {
      xmlFreeNode(b);
      b = NULL;
    }
    w2 = b ? add_wire(ed, from, u2) : NULL;
    w3 = w2 ? add_wire(ed, y, to) : NULL;
    ok = w3 && xmlSetProp(w, X("to"), X(newto));
  }
  if (!ok) { /* undo: the document is as before */
    uninsert(w3);
    uninsert(w2);
    uninsert(b);
  }
  free(u1);
  free(u2);
  free(y);
  free(newto);
  return ok ? 0 : bd_err_set(e, ed->path, 0, "out of memory");
}

int pr_edit_attach(pr_edit *ed, const char *from, const char *to, bd_err *e) {
  assert(ed);
  char fb[256], fp[256], tb[256], tp[256];
  if (!from || split_ref(from, 1, fb, fp, sizeof fb))
    return bd_err_set(e, ed->path, 0,
                      "edit: attach: source '%s' is not 'block.port' or 'block' (valid names)",
                      from ? from : "(null)");
  if (!to || split_ref(to, 0, tb, tp, sizeof tb))
    return bd_err_set(e, ed->path, 0,
                      "edit: attach: destination '%s' is not 'block.port' (valid names)",
                      to ? to : "(null)");
  xmlNodePtr src = root_named(ed, fb, 0);
  if (!src || is_elem(src, "outport") || (is_elem(src, "inport") && fp[0]))
    return bd_err_set(e, ed->path, 0, "edit: attach: no block or subsystem '%s' at the root", fb);
  xmlNodePtr dst = root_named(ed, tb, 0);
  if (!is_elem(dst, "block") && !is_elem(dst, "subsystem"))
    return bd_err_set(e, ed->path, 0, "edit: attach: no block or subsystem '%s' at the root", tb);
  /* the root wire that drives `to`, if any */
  xmlNodePtr w = NULL;
  size_t ts = 0, te = 0;
  char *tos = NULL;
  for (xmlNodePtr n = ed->root->children; n && !w; n = n->next) {
    if (!is_elem(n, "wire")) continue;
    char *t = prop(n, "to");
    if (t && !find_dest(t, to, tb, &ts, &te)) {
      w = n;
      tos = t;
    } else {
      free(t);
    }
  }
  if (!w) return add_wire(ed, from, to) ? 0 : bd_err_set(e, ed->path, 0, "out of memory");
  int n = 0, rc;
  xmlNodePtr signs = our_sum(ed, w, tp, &n);
  if (signs)
    rc = extend_sum(ed, w, signs, n, from) ? bd_err_set(e, ed->path, 0, "out of memory") : 0;
  else
    rc = insert_sum(ed, w, tos, ts, te, from, to, tp, e);
  free(tos);
  return rc;
}

/* ---- text and writing ----------------------------------------------------------------------- */

/* Serialise doc (ed->doc or a copy of it): the input's prolog bytes, the root element, a
 * newline, the nodes after the root one per line. malloc'd. */
static char *serialize(const pr_edit *ed, xmlDocPtr doc, size_t *len, bd_err *e) {
  xmlBufferPtr b = xmlBufferCreate();
  if (!b) {
    bd_err_set(e, ed->path, 0, "out of memory");
    return NULL;
  }
  const char *enc = doc->encoding ? (const char *)doc->encoding : "UTF-8";
  int ok = 1;
  if (!ed->prolog) { /* the prolog could not be located in the bytes: libxml2's own */
    xmlSaveCtxtPtr s = xmlSaveToBuffer(b, enc, XML_SAVE_AS_XML);
    ok = s && xmlSaveDoc(s, doc) >= 0;
    if (s) ok = xmlSaveClose(s) >= 0 && ok;
  } else {
    ok = xmlBufferAdd(b, X(ed->prolog), (int)ed->nprolog) == 0;
    xmlSaveCtxtPtr s = ok ? xmlSaveToBuffer(b, enc, XML_SAVE_AS_XML | XML_SAVE_NO_DECL) : NULL;
    xmlNodePtr root = xmlDocGetRootElement(doc);
    ok = s && root;
    for (xmlNodePtr n = root; ok && n; n = n->next) {
      ok = xmlSaveTree(s, n) >= 0 && xmlSaveFlush(s) >= 0 && xmlBufferAdd(b, X("\n"), 1) == 0;
    }
    if (s) ok = xmlSaveClose(s) >= 0 && ok;
  }
  char *r = NULL;
  if (ok) {
    size_t n = (size_t)xmlBufferLength(b);
    r = malloc(n + 1);
    if (r) {
      memcpy(r, xmlBufferContent(b), n);
      r[n] = '\0';
      if (len) *len = n;
    }
  }
  xmlBufferFree(b);
  if (!r) bd_err_set(e, ed->path, 0, "cannot serialise the edited diagram (out of memory)");
  return r;
}

char *pr_edit_text(pr_edit *ed, size_t *len, bd_err *e) {
  assert(ed);
  return serialize(ed, ed->doc, len, e);
}

/* The path from directory dir to file, both canonical absolute paths: "../x/y"; the absolute
 * file when they share no component. malloc'd. */
static char *relpath(const char *dir, const char *file) {
  size_t i = 0, common = 0; /* common: the '/' ending the shared leading components */
  for (;; i++) {
    if (!dir[i] && file[i] == '/') { /* all of dir is shared */
      common = i;
      break;
    }
    if (dir[i] != file[i] || !dir[i]) break;
    if (dir[i] == '/') common = i;
  }
  if (common == 0) return strdup(file);
  int up = 0;
  for (const char *p = dir + common; *p; p++) up += *p == '/';
  const char *rest = file + common + 1;
  char *r = malloc((size_t)up * 3 + strlen(rest) + 1);
  if (!r) return NULL;
  char *o = r;
  for (int k = 0; k < up; k++, o += 3) memcpy(o, "../", 3);
  strcpy(o, rest);
  return r;
}

/* The canonical path of rel resolved from the input's directory when it names an existing
 * regular file, else NULL. malloc'd. */
static char *resolve(const pr_edit *ed, const char *rel) {
  char *joined = NULL;
  if (asprintf(&joined, "%s/%s", ed->dir_real, rel) < 0) return NULL;
  struct stat st;
  char *r = NULL;
  if (stat(joined, &st) == 0 && S_ISREG(st.st_mode)) r = realpath(joined, NULL);
  free(joined);
  return r;
}

/* A param value that may be a relative file name: no spaces, not a number, has '/' or '.'. */
static int maybe_file(const char *v) {
  if (!v || !*v || v[0] == '/' || strpbrk(v, " \t\n\r")) return 0;
  char *end;
  (void)strtod(v, &end);
  if (*end == '\0') return 0;
  return strchr(v, '/') || strchr(v, '.');
}

/* Rewrite one attribute of n naming a file relative to the input's directory so that it
 * resolves from out_dir. */
static int rewrite_attr(const pr_edit *ed, xmlNodePtr n, const char *attr, const char *out_dir,
                        int param) {
  char *v = prop(n, attr);
  if (!v || v[0] == '/' || (param && !maybe_file(v))) {
    free(v);
    return 0;
  }
  char *real = resolve(ed, v);
  free(v);
  if (!real) return 0;
  char *nv = relpath(out_dir, real);
  free(real);
  int rc = nv && xmlSetProp(n, X(attr), X(nv)) ? 0 : -1;
  free(nv);
  return rc;
}

static int rewrite_paths(const pr_edit *ed, xmlNodePtr n, const char *out_dir) {
  for (; n; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    if (is_elem(n, "subsystem") && rewrite_attr(ed, n, "src", out_dir, 0)) return -1;
    if (is_elem(n, "param") && rewrite_attr(ed, n, "value", out_dir, 1)) return -1;
    if (rewrite_paths(ed, n->children, out_dir)) return -1;
  }
  return 0;
}

/* Refuse path when it is the opened file (any name of it) or a directory. */
static int check_target(const pr_edit *ed, const char *path, bd_err *e) {
  struct stat st, now;
  if (stat(path, &st) == 0) {
    int same = st.st_dev == ed->dev && st.st_ino == ed->ino;
    if (!same && stat(ed->path, &now) == 0)
      same = st.st_dev == now.st_dev && st.st_ino == now.st_ino;
    if (same)
      return bd_err_set(e, path, 0,
                        "refusing to overwrite the diagram being edited (%s); write the edited "
                        "copy to another file",
                        ed->path);
    if (S_ISDIR(st.st_mode)) return bd_err_set(e, path, 0, "cannot write: is a directory");
  }
  return 0;
}

int pr_edit_write(pr_edit *ed, const char *path, bd_err *e) {
  assert(ed);
  if (!path || !*path) return bd_err_set(e, ed->path, 0, "edit: no output file named");
  if (check_target(ed, path, e)) return -1;
  /* the file written: through symlinks to their target; standard output as from here */
  char *target = bd_out_is_stdout(path) ? strdup("./-") : bd_out_target(path);
  char *dir = target ? dir_of(target) : NULL;
  free(target);
  if (!dir) return bd_err_set(e, path, 0, "cannot write: %s", strerror(errno));
  char *out_dir = realpath(dir, NULL);
  if (!out_dir) {
    bd_err_set(e, path, 0, "cannot write: %s", strerror(errno));
    free(dir);
    return -1;
  }
  char *text = NULL;
  size_t len = 0;
  if (strcmp(out_dir, ed->dir_real)) { /* another directory: rewrite relative paths */
    xmlDocPtr copy = xmlCopyDoc(ed->doc, 1);
    if (!copy || rewrite_paths(ed, xmlDocGetRootElement(copy), out_dir))
      bd_err_set(e, ed->path, 0, "out of memory");
    else
      text = serialize(ed, copy, &len, e);
    if (copy) xmlFreeDoc(copy);
  } else {
    text = serialize(ed, ed->doc, &len, e);
  }
  const char *const in[] = {ed->path};
  int rc = text ? bd_out_write(path, text, len, in, 1, e) : -1;
  free(text);
  free(dir);
  free(out_dir);
  return rc;
}
