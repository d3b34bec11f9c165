/* view_size.c: the image size a frame of a scene is drawn at (scene.h). */
#include "scenes/scene.h"

/* See scene.h. */
void scene_frame_size(const scene *s, int width, int height, int *w, int *h) {
    if (width && !height)
        height = (int)(((long long)width * s->view.height + s->view.width / 2) / s->view.width);
    if (height && !width)
        width = (int)(((long long)height * s->view.width + s->view.height / 2) / s->view.height);
    *w = width;
    *h = height;
}
