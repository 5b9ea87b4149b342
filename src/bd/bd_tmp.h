/* bd_tmp.h: temporary files, directories and helper processes that a signal or an exit() must
 * not leave behind: a registry cleaned by a SIGINT/SIGTERM/SIGHUP/SIGPIPE handler and at exit. */
#ifndef BD_TMP_H
#define BD_TMP_H

#include <signal.h>
#include <sys/types.h>

#define BD_TMP_SLOTS 1024  /* paths registered at once (more are not cleaned up) */
#define BD_TMP_PATH 1024   /* longest path registered, with its NUL (longer: not cleaned up) */
#define BD_TMP_CHILDREN 16 /* helper processes registered at once */

/* Register a temporary file (dir 0) or directory (dir 1) to be removed if the process ends by
 * one of the signals above or calls exit() with it still registered. Installs the handler on
 * first use (only for signals whose disposition is the default, so an ignored SIGPIPE or a
 * nohup'd SIGHUP stays as it was). Thread-safe. 0, or -1 when the registry is full or the path
 * too long (the path is then simply not cleaned up). */
int bd_tmp_add(const char *path, int dir);
/* mkostemp(templ, O_CLOEXEC) and mkdtemp(templ), registered: the signals are blocked from
 * before the file exists until it is registered, so none can leave it behind. The fd (-1) or
 * templ (NULL) with errno set, as the calls they wrap. */
int bd_tmp_mkstemp(char *templ);
char *bd_tmp_mkdtemp(char *templ);
/* Forget path (after it was removed or renamed into place). NULL and unknown paths are
 * ignored. */
void bd_tmp_remove(const char *path);

/* Block the cleanup signals (the previous mask in *old) while making something and registering
 * it, then restore *old (for a child: start it with *old, POSIX_SPAWN_SETSIGMASK). */
void bd_tmp_block(sigset_t *old);
void bd_tmp_unblock(const sigset_t *old);

/* A child process (gnuplot) writing into a registered directory: killed (SIGKILL) and reaped by
 * the handler before the files are removed, so that it cannot recreate them. */
int bd_tmp_add_child(pid_t pid);
void bd_tmp_remove_child(pid_t pid);

#endif
