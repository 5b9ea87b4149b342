/* pr_edit.h: edit a copy of a diagram (libxml2 tree edits keeping the comments and layout). */
#ifndef PR_EDIT_H
#define PR_EDIT_H

#include <stddef.h>

#include "bd_err.h"

/* An open diagram being edited: its libxml2 tree with every whitespace text node and comment,
 * the bytes before its root element as written (XML declaration, leading comments, blank
 * lines), and the identity of the file it came from (so it is never overwritten).
 *
 * Edits happen at the root <diagram>, at one insertion point: after its last child, before
 * </diagram>, each new element on a line of its own indented like the root's children (the
 * indentation of the file's first root child, two spaces if it has none). Nothing already in
 * the file moves; existing elements keep their attributes and attribute order. The only
 * changes to existing text: pr_edit_param replaces a value (and unit) in place, and
 * pr_edit_attach rewrites one destination of an existing <wire> in place when it inserts a
 * sum block.
 *
 * Names given to the functions (blocks, types, parameters, ports) must follow the netlist's
 * rules (doc/netlist.md: letters, digits, '_' and '-'); other text (values, units, signals,
 * comments) must be UTF-8 without control characters (a comment may hold newlines, but not
 * "--" nor end with '-'). Values are written as attribute values, escaped by libxml2. Every
 * function that can fail returns -1 (or NULL) with e set to "FILE: message" (FILE the opened
 * diagram) and leaves the document unchanged. */
typedef struct pr_edit pr_edit;

/* Parse path for editing under the loader's policy (bd_xml_read_keep: no DTD, the diagram
 * size limit, no network or external entities; whitespace and comments kept). The root must
 * be <diagram>. NULL with e set. */
pr_edit *pr_edit_open(const char *path, bd_err *e);
/* Free ed (NULL is fine). */
void pr_edit_free(pr_edit *ed);

/* A comment at the insertion point, after a blank line (a comment starts a group of additions).
 * text is written as <!-- text -->; its further lines (after '\n') are indented to align under
 * the first. */
int pr_edit_comment(pr_edit *ed, const char *text, bd_err *e);

/* A root <param name="NAME" value="VALUE" [unit="UNIT"]/> at the insertion point, with an
 * optional comment after it on the same line (comment NULL: none). When a root param of that
 * name exists, it is changed in place instead: its value (a ref="..." becomes value="...",
 * keeping its place among the attributes) and its unit (set, or removed when unit is NULL); its
 * own trailing comments stay, and comment, if given, is added after them on the same line. */
int pr_edit_param(pr_edit *ed, const char *name, const char *value, const char *unit,
                  const char *comment, bd_err *e);

/* A root <block name="NAME" type="TYPE"> with one <param name value [unit]/> child per line
 * (indented like the children of the file's own blocks, else twice the root indentation), at
 * the insertion point; <block .../> when there are no params. pnames, pvalues: NULL-terminated
 * arrays of the same length (pnames may be NULL for none); punits NULL, or an array of the same
 * length whose NULL entries mean no unit. Errors: a name already used at the root by a block,
 * subsystem, inport or outport; a parameter given twice; invalid names. The block type is not
 * checked here (loading the result does that). */
int pr_edit_block(pr_edit *ed, const char *name, const char *type, const char *const *pnames,
                  const char *const *pvalues, const char *const *punits, bd_err *e);

/* Set parameter name of the root block (or subsystem instance) `block` to value [unit]: an
 * existing <param> child of that name is changed in place (as pr_edit_param does), else a new
 * one follows the block's last <param> (and its comments on the same line), separated from it
 * as that one is from the node before it (inline stays inline); the first setting of a
 * <block .../> goes on a line of its own. For calibrating a block already in the file, e.g. an
 * effect added by an earlier diagnosis.
 * Errors: no such root block or subsystem; an inline subsystem (its params are definitions). */
int pr_edit_block_param(pr_edit *ed, const char *block, const char *name, const char *value,
                        const char *unit, bd_err *e);

/* Connect the output `from` ("blk.port", or "blk" for a block with one output; blk a root block
 * or subsystem, or a root inport of a subsystem definition) to the input `to` ("blk.port" or
 * "sub.port": exactly one '.'; blk a root block or subsystem). Three cases:
 *  - `to` is not driven by a root <wire>: a new <wire from to/>.
 *  - `to` is driven by a root wire (alone or among its space-separated destinations; a bare
 *    destination "blk" counts as driving `to` "blk.port"): a `sum` block named after the port
 *    ("PORT_sum", or "PORT_sum_2", ... when taken) with signs "++" is inserted; the old wire's
 *    destination is rewritten in place to SUM.u1 (its other destinations stay), a new wire
 *    takes `from` to SUM.u2, and SUM.y drives `to`.
 *  - `to` is driven by such a sum block (type sum, named PORT_sum or PORT_sum_N, signs only
 *    '+', its output wired to `to` alone): its signs grow by one '+' and `from` goes to the new
 *    input SUM.u(n+1).
 * So every signal attached to one input adds. Ports are not checked against the block types
 * (loading the result does that). */
int pr_edit_attach(pr_edit *ed, const char *from, const char *to, bd_err *e);

/* A root <log signal="SIGNAL" [as="AS"] [unit="UNIT"]/> at the insertion point. as and unit
 * may be NULL. Error: as is not a valid name, or another root <log> already uses it. */
int pr_edit_log(pr_edit *ed, const char *signal, const char *as, const char *unit, bd_err *e);

/* A name not used by any root element (block, subsystem, inport, outport or param): stem, else
 * stem_2, stem_3, ... Written into buf (n bytes). 0, or -1 when stem is not a valid name, buf is
 * too small, or no name up to stem_99999 is free. */
int pr_edit_unique_name(pr_edit *ed, const char *stem, char *buf, size_t n);

/* The document as text (malloc'd, NUL-terminated; *len its length if len is not NULL): exactly
 * what pr_edit_write writes into the input's own directory. The bytes before the root element
 * are the input's, as written; everything from the root element on is libxml2's serialisation
 * of the tree (XML_SAVE_AS_XML, no reformatting; in the input's encoding), then one newline,
 * then any comments after the root element, one per line. For an unedited diagram this is the
 * input byte for byte, except that the end of an empty element is written "/>" (not "></x>"
 * nor " />"), attribute values in double quotes with '<', '>', '&', '"' escaped, and blank lines
 * after the root element are dropped. */
char *pr_edit_text(pr_edit *ed, size_t *len, bd_err *e);

/* Write the document to path through bd_out.h: a regular file atomically (a temporary beside
 * it, TARGET.tmp.XXXXXX, written, fsync'd, renamed over it, the directory then fsync'd; on any
 * error nothing is left); a symlink is written through to its target (the link stays); a
 * device or FIFO is written in place, "-" to standard output.
 * Refused (error, nothing written): path is the opened file, or any existing file with its
 * device and inode (a hard link, or a symlink to it), or the file that is there now under the
 * opened name; a directory.
 *
 * Relative paths in a diagram resolve from its own directory. When the directory of the file
 * written (path's target; "-": the working directory) is not the input's (by realpath), these are rewritten so they name the same files from the new place:
 *  - the src="..." of every <subsystem> in the file, when relative and naming an existing file;
 *  - the value="..." of every <param> in the file (at the root, in blocks and subsystem
 *    instances, in inline subsystems), when it is relative, is not a number, contains '/' or
 *    '.', and names an existing regular file from the input's directory.
 * The new text is the path from the output directory to the file's realpath ("../data/x.csv"),
 * or the absolute realpath when the two share nothing below "/". Nothing else is rewritten:
 * <logging file="..."> names an output and stays relative to the new file; values that name no
 * existing file (expressions, names, missing files) stay as written. pr_edit_text and the
 * document in ed are not changed by the rewriting. */
int pr_edit_write(pr_edit *ed, const char *path, bd_err *e);

#endif
