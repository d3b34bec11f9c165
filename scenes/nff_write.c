/* nff_write.c: writing a scene as NFF, every triangle a `pp 3` record. */
#include "scenes/nff.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Write s to f (see nff.h). */
int scene_nff_write(const scene *s, FILE *f) {
    const scene_view *v = &s->view;
    fprintf(f, "# %s: %zu triangles (%zu of the object)\n", s->name, s->ntris,
            s->nobject_tris);
    fprintf(f, "b %.9g %.9g %.9g\n", s->background[0], s->background[1], s->background[2]);
    fprintf(f, "v\nfrom %.9g %.9g %.9g\nat %.9g %.9g %.9g\nup %.9g %.9g %.9g\n",
            v->from[0], v->from[1], v->from[2], v->at[0], v->at[1], v->at[2],
            v->up[0], v->up[1], v->up[2]);
    fprintf(f, "angle %.9g\nhither %.9g\nresolution %d %d\n", v->angle_deg, v->hither,
            v->width, v->height);
    for (size_t i = 0; i < s->nlights; i++) {
        const scene_light *l = &s->lights[i];
        fprintf(f, "l %.9g %.9g %.9g", l->pos[0], l->pos[1], l->pos[2]);
        if (l->color[0] != 1 || l->color[1] != 1 || l->color[2] != 1)
            fprintf(f, " %.9g %.9g %.9g", l->color[0], l->color[1], l->color[2]);
        fputc('\n', f);
    }
    size_t current = SIZE_MAX;
    for (size_t i = 0; i < s->ntris; i++) {
        const scene_tri *t = &s->tris[i];
        if (t->material != current && t->material < s->nmats) {
            const scene_material *m = &s->mats[t->material];
            fprintf(f, "f %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", m->color[0],
                    m->color[1], m->color[2], m->kd, m->ks, m->shine, m->transmittance, m->ior);
            current = t->material;
        }
        fputs("pp 3\n", f);
        for (int k = 0; k < 3; k++)
            fprintf(f, "%.9g %.9g %.9g %.9g %.9g %.9g\n", t->p[k][0], t->p[k][1], t->p[k][2],
                    t->n[k][0], t->n[k][1], t->n[k][2]);
    }
    return ferror(f) ? -1 : 0;
}

/* Write s to path via a temporary file and a rename (see nff.h). */
int scene_nff_write_file(const scene *s, const char *path, char *err,
                         size_t errlen) {
    size_t n = strlen(path);
    char *tmp = malloc(n + 16);
    if (!tmp) {
        snprintf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".tmp.XXXXXX", 12);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot create: %s", path, strerror(errno));
        free(tmp);
        return -1;
    }
    FILE *f = fdopen(fd, "w");
    if (!f) {
        snprintf(err, errlen, "%s: cannot create: %s", path, strerror(errno));
        close(fd);
        unlink(tmp);
        free(tmp);
        return -1;
    }
    int rc = scene_nff_write(s, f);
    if (fclose(f) != 0) rc = -1;
    /* mkstemp makes the file 0600; give it the usual permissions. */
    if (rc == 0) {
        mode_t mask = umask(0);
        umask(mask);
        chmod(tmp, 0666 & ~mask);
    }
    if (rc == 0 && rename(tmp, path) != 0) rc = -1;
    if (rc) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        unlink(tmp);
    }
    free(tmp);
    return rc;
}
