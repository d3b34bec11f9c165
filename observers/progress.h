/* progress.h: a line on standard error for an observer's step that takes
 * longer than a second (a large trace written, a timeline drawn), so that
 * a long wait is never silent. Host time only: nothing simulated reads it.
 */
#ifndef OBS_PROGRESS_H
#define OBS_PROGRESS_H

#include <time.h>

typedef struct obs_progress {
    struct timespec start;
    const char *what, *path;
} obs_progress;

/* Start step `what` (an option, "--trace") writing path: after a second,
 * "deltasim: --trace F: writing..." appears on stderr. */
void obs_progress_begin(obs_progress *p, const char *what, const char *path);

/* End it: when the line appeared, "deltasim: --trace F: done in 2.3 s". */
void obs_progress_end(obs_progress *p);

#endif
