/* progress.c: a one-second timer per observer step (progress.h). */
#include "observers/progress.h"

#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/time.h>
#include <unistd.h>

/* The line the timer writes, and whether it did (the handler may only
 * write(2) and set a flag). */
static char pending[512];
static size_t pending_len;
static volatile sig_atomic_t shown;
static struct sigaction previous;

/* SIGALRM: the step has run a second. */
static void on_alarm(int sig) {
    (void)sig;
    if (pending_len && write(STDERR_FILENO, pending, pending_len) >= 0) shown = 1;
}

/* See progress.h. */
void obs_progress_begin(obs_progress *p, const char *what, const char *path) {
    p->what = what;
    p->path = path;
    clock_gettime(CLOCK_MONOTONIC, &p->start);
    int n = snprintf(pending, sizeof pending, "deltasim: %s %s: writing...\n", what, path);
    pending_len = n < 0 ? 0 : (size_t)n < sizeof pending ? (size_t)n : sizeof pending - 1;
    shown = 0;
    /* SA_RESTART: the writes and waits the step makes carry on */
    struct sigaction sa = {.sa_handler = on_alarm, .sa_flags = SA_RESTART};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGALRM, &sa, &previous);
    struct itimerval one = {.it_value = {.tv_sec = 1}};
    setitimer(ITIMER_REAL, &one, NULL);
}

/* See progress.h. */
void obs_progress_end(obs_progress *p) {
    struct itimerval off = {{0, 0}, {0, 0}};
    setitimer(ITIMER_REAL, &off, NULL);
    sigaction(SIGALRM, &previous, NULL);
    if (!shown) return;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    double s =
        (double)(now.tv_sec - p->start.tv_sec) + 1e-9 * (double)(now.tv_nsec - p->start.tv_nsec);
    fprintf(stderr, "deltasim: %s %s: done in %.1f s\n", p->what, p->path, s);
}
