/* The scene of Paul Heckbert's minray, the business-card ray tracer, as printed in the
   lecture notes: a glass sphere in front of a red and a cyan sphere, lit by two big
   spheres behind the camera. A contest-style `ray.h`: these lines are valid C, so the
   original program (../shared/reference/minray_oracle.c) can #include this very file.
   Each sphere: centre x y z, colour r g b, radius, kd ks kt kl ir. */
#define DEPTH 3
#define SIZE 512
#define AOV 25
#define NSPHERE 5
AMBIENT = {.02, .02, .02};
SPHERE = {
  0., 6., .5,    1., 1., 1.,   .9,  .05, .2, .85, 0.,  1.7, /* glass */
  -1., 8., -.5,  1., .5, .2,   1.,  .7,  .3, 0.,  .05, 1.2, /* red, faintly glowing */
  1., 8., -.5,   .1, .8, .8,   1.,  .3,  .7, 0.,  0.,  1.2, /* cyan mirror */
  3., -6., 15.,  1., .8, 1.,   7.,  0.,  0., 0.,  .6,  1.5, /* light */
  -3., -3., 12., .8, 1., 1.,   5.,  0.,  0., 0.,  .5,  1.5, /* light */
};
