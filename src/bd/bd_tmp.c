/* bd_tmp.c: the registry of temporary paths and helper processes, emptied by a signal handler
 * that uses only async-signal-safe calls (kill, waitpid, unlink, rmdir, raise, _exit). */
#include "bd_tmp.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

enum { SLOT_FREE = 0, SLOT_BUSY = 1, SLOT_LIVE = 2 };

/* Process state, and the one writable global of the runtime: a signal handler can reach
 * nothing else. A slot's path is written while it is BUSY (under the lock) and read by the
 * handler only once it is LIVE. */
static struct tmp_slot {
  _Atomic int state;       /* SLOT_* */
  int dir;                 /* 1: a directory (rmdir, after the files) */
  char path[BD_TMP_PATH];  /* as registered */
} slots[BD_TMP_SLOTS];
static _Atomic pid_t children[BD_TMP_CHILDREN]; /* 0: free */
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t once = PTHREAD_ONCE_INIT;
static const int signals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

/* Kill and reap the children, remove the files, then the directories. Async-signal-safe. */
static void cleanup(void) {
  const int saved = errno;
  for (int i = 0; i < BD_TMP_CHILDREN; i++) {
    const pid_t p = atomic_load(&children[i]);
    if (p <= 0) continue;
    kill(p, SIGKILL);
    while (waitpid(p, NULL, 0) < 0 && errno == EINTR) {
    }
    atomic_store(&children[i], 0);
  }
  for (int i = 0; i < BD_TMP_SLOTS; i++)
    if (atomic_load(&slots[i].state) == SLOT_LIVE && !slots[i].dir) {
      unlink(slots[i].path);
      atomic_store(&slots[i].state, SLOT_FREE);
    }
  for (int pass = 0; pass < 2; pass++) /* twice: a directory inside another one */
    for (int i = BD_TMP_SLOTS - 1; i >= 0; i--)
      if (atomic_load(&slots[i].state) == SLOT_LIVE && slots[i].dir &&
          (rmdir(slots[i].path) == 0 || errno == ENOENT))
        atomic_store(&slots[i].state, SLOT_FREE);
  errno = saved;
}

static void on_signal(int sig) {
  cleanup();
  /* SA_RESETHAND restored the default action and SA_NODEFER leaves the signal unblocked, so
   * this ends the process as the signal would have, with the status the caller expects */
  raise(sig);
  _exit(128 + sig);
}

static void at_exit(void) { cleanup(); }

static void install(void) {
  for (size_t i = 0; i < sizeof signals / sizeof signals[0]; i++) {
    struct sigaction old;
    if (sigaction(signals[i], NULL, &old) != 0) continue;
    if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue; /* keep ignores */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_NODEFER;
    sigaction(signals[i], &sa, NULL);
  }
  atexit(at_exit);
}

int bd_tmp_add(const char *path, int dir) {
  assert(path);
  const size_t n = strlen(path);
  if (n == 0 || n >= BD_TMP_PATH) return -1;
  pthread_once(&once, install);
  int rc = -1;
  pthread_mutex_lock(&lock);
  for (int i = 0; i < BD_TMP_SLOTS; i++) {
    int expect = SLOT_FREE;
    if (!atomic_compare_exchange_strong(&slots[i].state, &expect, SLOT_BUSY)) continue;
    memcpy(slots[i].path, path, n + 1);
    slots[i].dir = dir != 0;
    atomic_store(&slots[i].state, SLOT_LIVE);
    rc = 0;
    break;
  }
  pthread_mutex_unlock(&lock);
  return rc;
}

void bd_tmp_block(sigset_t *old) {
  pthread_once(&once, install);
  sigset_t set;
  sigemptyset(&set);
  for (size_t i = 0; i < sizeof signals / sizeof signals[0]; i++) sigaddset(&set, signals[i]);
  pthread_sigmask(SIG_BLOCK, &set, old);
}

void bd_tmp_unblock(const sigset_t *old) { pthread_sigmask(SIG_SETMASK, old, NULL); }

int bd_tmp_mkstemp(char *templ) {
  sigset_t old;
  bd_tmp_block(&old);
  const int fd = mkostemp(templ, O_CLOEXEC);
  const int err = errno;
  if (fd >= 0) bd_tmp_add(templ, 0);
  bd_tmp_unblock(&old);
  errno = err;
  return fd;
}

char *bd_tmp_mkdtemp(char *templ) {
  sigset_t old;
  bd_tmp_block(&old);
  char *d = mkdtemp(templ);
  const int err = errno;
  if (d) bd_tmp_add(templ, 1);
  bd_tmp_unblock(&old);
  errno = err;
  return d;
}

void bd_tmp_remove(const char *path) {
  if (!path) return;
  pthread_mutex_lock(&lock);
  for (int i = 0; i < BD_TMP_SLOTS; i++)
    if (atomic_load(&slots[i].state) == SLOT_LIVE && !strcmp(slots[i].path, path)) {
      atomic_store(&slots[i].state, SLOT_FREE);
      break;
    }
  pthread_mutex_unlock(&lock);
}

int bd_tmp_add_child(pid_t pid) {
  assert(pid > 0);
  pthread_once(&once, install);
  for (int i = 0; i < BD_TMP_CHILDREN; i++) {
    pid_t expect = 0;
    if (atomic_compare_exchange_strong(&children[i], &expect, pid)) return 0;
  }
  return -1;
}

void bd_tmp_remove_child(pid_t pid) {
  for (int i = 0; i < BD_TMP_CHILDREN; i++) {
    pid_t expect = pid;
    if (atomic_compare_exchange_strong(&children[i], &expect, 0)) return;
  }
}
