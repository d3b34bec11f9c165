/* time.c: simulated times written by people ("1.5ms", "150us:300us")
 * read exactly (sim.h). */
#include <ctype.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "sim/sim.h"

/* A simulated time: digits with an optional fraction and unit (s, ms,
 * us, ns, ps; none: ms), exact in picoseconds; 0, or -1 when it is not
 * one or passes about 100 days. */
static int parse_one(const char *text, const char *end, sim_time *out) {
    static const struct {
        const char *unit;
        sim_time ps;
    } units[] = {{"ps", SIM_PS}, {"ns", SIM_NS}, {"us", SIM_US},
                 {"ms", SIM_MS}, {"s", SIM_SEC}, {"", SIM_MS}};
    const char *p = text;
    int64_t whole = 0, frac = 0, scale = 1;
    if (p == end || !isdigit((unsigned char)*p)) return -1;
    for (; p < end && isdigit((unsigned char)*p); p++) {
        if (whole > 100000000) return -1;
        whole = whole * 10 + (*p - '0');
    }
    if (p < end && *p == '.')
        for (p++; p < end && isdigit((unsigned char)*p); p++)
            if (scale < SIM_SEC) frac = frac * 10 + (*p - '0'), scale *= 10;
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
        size_t n = strlen(units[i].unit);
        if ((size_t)(end - p) != n || strncmp(p, units[i].unit, n)) continue;
        sim_time ps = units[i].ps;
        if (whole > INT64_MAX / 4 / ps) return -1;
        *out = whole * ps + frac * ps / scale; /* a fraction finer than 1 ps is cut */
        return 0;
    }
    return -1;
}

/* See sim.h. */
int sim_time_span_parse(const char *text, sim_time span[2]) {
    const char *colon = strchr(text, ':');
    if (!colon || parse_one(text, colon, &span[0]) ||
        parse_one(colon + 1, colon + strlen(colon), &span[1]) || span[0] >= span[1])
        return -1;
    return 0;
}
