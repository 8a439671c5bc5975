/* A stand-in body tracker: plays a recording through the tracker bridge as a live tracker would,
 * in real time (or `--speed` times faster) by the recording's own frame times. Written in C and
 * linked with libdeixis_tracker alone, as a tracker outside deixis is.
 *
 *   replay_tracker --format hupba FILE.csv    Kinect v2 (25 joints) and its _faces.csv, 30 Hz rows
 *   replay_tracker --format utkinect FILE.txt Kinect v1 (20 joints), rows at their frame numbers
 *                  [--domain N] [--system S] [--speed X] [--wait-ms T] [--floor-depth H]
 *
 * --floor-depth H: also a 512x424 depth image (Kinect v2 intrinsics) of a level, empty floor H m
 * under the sensor, every sixth body frame (5 Hz): the recordings have no depth images.
 *
 * UTKinect's rows come at 7-15 Hz on a 30 Hz frame numbering; a frame number given twice keeps
 * its last row (a tracker never gives two frames one time stamp; the dataset reader does the
 * same). Exit 0 when every frame was published, 1 on an error, 2 on a usage error.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "deixis_tracker.h"

#define MAX_LINE 65536

typedef struct {
  int64_t t_ns;
  int tracked;
  uint64_t id;
  deixis_joint joints[25];
  int joint_count;
  deixis_face face;
  int has_face;
} frame;

static frame* frames;
static size_t nframes, capframes;

static frame* push_frame(void) {
  if (nframes == capframes) {
    capframes = capframes ? capframes * 2 : 1024;
    frames = realloc(frames, capframes * sizeof(frame));
    if (!frames) {
      fprintf(stderr, "replay_tracker: out of memory\n");
      exit(1);
    }
  }
  memset(&frames[nframes], 0, sizeof(frame));
  return &frames[nframes++];
}

/* The i-th comma-separated field of `line` (0-based), or NULL. */
static const char* field(const char* line, int i) {
  const char* p = line;
  for (int k = 0; k < i; ++k) {
    p = strchr(p, ',');
    if (!p) return NULL;
    ++p;
  }
  return p;
}

static int read_hupba(const char* path) {
  FILE* f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "replay_tracker: %s: %s\n", path, strerror(errno));
    return -1;
  }
  static char line[MAX_LINE];
  int row = 0;
  while (fgets(line, sizeof line, f)) {
    if (++row <= 2) continue; /* "sep=, " and the header */
    if (strspn(line, " \r\n") == strlen(line)) continue;
    frame* fr = push_frame();
    fr->t_ns = (int64_t)((double)(nframes - 1) * 1e9 / 30.0 + 0.5);
    fr->joint_count = 25;
    const char* ts = field(line, 4);
    const char* id = field(line, 5);
    if (!ts || !id) goto bad;
    fr->tracked = atoi(ts) != 0;
    fr->id = strtoull(id, NULL, 10);
    for (int j = 0; j < 25; ++j) {
      const char* p = field(line, 6 + j);
      int type, state;
      float x, y, z;
      if (!p || sscanf(p, " %d %f %f %f %d", &type, &x, &y, &z, &state) != 5 || type != j) goto bad;
      /* Kinect v2's TrackingState as the bridge's confidence. */
      fr->joints[j] = (deixis_joint){x, y, z, state == 2 ? 1.0f : state == 1 ? 0.25f : 0.0f};
    }
    continue;
  bad:
    fprintf(stderr, "replay_tracker: %s:%d: not a HuPBA skeleton row\n", path, row);
    fclose(f);
    return -1;
  }
  fclose(f);
  /* The faces, row-aligned, beside it: FaceRotation (field 7) is a quaternion "x y z w". */
  char faces[4096];
  const char* dot = strrchr(path, '.');
  snprintf(faces, sizeof faces, "%.*s_faces.csv", (int)(dot ? dot - path : (long)strlen(path)),
           path);
  f = fopen(faces, "r");
  if (!f) return 0;
  row = 0;
  size_t k = 0;
  while (fgets(line, sizeof line, f)) {
    if (++row <= 2) continue;
    if (strspn(line, " \r\n") == strlen(line)) continue;
    const char* q = field(line, 7);
    float x, y, z, w;
    if (k >= nframes || !q || sscanf(q, " %f %f %f %f", &x, &y, &z, &w) != 4) {
      fprintf(stderr, "replay_tracker: %s:%d: not a face row of the skeleton file\n", faces, row);
      fclose(f);
      return -1;
    }
    deixis_face_from_quaternion(x, y, z, w, &frames[k].face);
    frames[k].has_face = 1;
    ++k;
  }
  fclose(f);
  if (k != nframes) {
    fprintf(stderr, "replay_tracker: %s: %zu face rows for %zu skeleton rows\n", faces, k, nframes);
    return -1;
  }
  return 0;
}

static int read_utkinect(const char* path) {
  FILE* f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "replay_tracker: %s: %s\n", path, strerror(errno));
    return -1;
  }
  static char line[MAX_LINE];
  int row = 0;
  while (fgets(line, sizeof line, f)) {
    ++row;
    char* p = line;
    char* end;
    double number = strtod(p, &end);
    if (end == p) continue; /* a blank line */
    p = end;
    frame fr;
    memset(&fr, 0, sizeof fr);
    fr.t_ns = (int64_t)(number * 1e9 / 30.0 + 0.5);
    fr.tracked = 1;
    fr.joint_count = 20;
    for (int j = 0; j < 20; ++j) {
      float v[3];
      for (int c = 0; c < 3; ++c) {
        v[c] = strtof(p, &end);
        if (end == p) {
          fprintf(stderr, "replay_tracker: %s:%d: expected a frame number and 60 coordinates\n",
                  path, row);
          fclose(f);
          return -1;
        }
        p = end;
      }
      fr.joints[j] = (deixis_joint){v[0], v[1], v[2], 1.0f};
    }
    if (nframes > 0 && frames[nframes - 1].t_ns == fr.t_ns)
      frames[nframes - 1] = fr; /* the same frame number again: its last row */
    else
      *push_frame() = fr;
  }
  fclose(f);
  return 0;
}

static int64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static void sleep_until(int64_t t) {
  struct timespec ts = {(time_t)(t / 1000000000), (long)(t % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
  }
}

static int usage(void) {
  fprintf(stderr,
          "usage: replay_tracker --format hupba|utkinect FILE [--domain N] [--system S] "
          "[--speed X] [--wait-ms T] [--floor-depth H]\n");
  return 2;
}

int main(int argc, char** argv) {
  const char *format = NULL, *file = NULL, *system = "deixis";
  unsigned domain = 0;
  double speed = 1.0, floor_depth = 0;
  int wait_ms = 20000;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--format") && i + 1 < argc)
      format = argv[++i];
    else if (!strcmp(argv[i], "--domain") && i + 1 < argc)
      domain = (unsigned)atoi(argv[++i]);
    else if (!strcmp(argv[i], "--system") && i + 1 < argc)
      system = argv[++i];
    else if (!strcmp(argv[i], "--speed") && i + 1 < argc)
      speed = atof(argv[++i]);
    else if (!strcmp(argv[i], "--wait-ms") && i + 1 < argc)
      wait_ms = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--floor-depth") && i + 1 < argc)
      floor_depth = atof(argv[++i]);
    else if (argv[i][0] != '-' && !file)
      file = argv[i];
    else
      return usage();
  }
  if (!format || !file || !(speed > 0)) return usage();
  int rc = !strcmp(format, "hupba")      ? read_hupba(file)
           : !strcmp(format, "utkinect") ? read_utkinect(file)
                                         : (usage(), -2);
  if (rc == -2) return 2;
  if (rc != 0 || nframes == 0) {
    if (rc == 0) fprintf(stderr, "replay_tracker: %s: no frames\n", file);
    return 1;
  }

  deixis_tracker_config config;
  deixis_tracker_config_init(&config);
  config.domain = domain;
  config.system = system;
  char error[512];
  deixis_tracker* t = deixis_tracker_open(&config, error, sizeof error);
  if (!t) {
    fprintf(stderr, "replay_tracker: %s\n", error);
    return 1;
  }
  if (deixis_tracker_wait_for_readers(t, wait_ms) != 1) {
    fprintf(stderr, "replay_tracker: nobody reads the body topic after %d ms\n", wait_ms);
    deixis_tracker_close(t);
    return 1;
  }
  const deixis_layout layout =
      frames[0].joint_count == 25 ? DEIXIS_LAYOUT_KINECT_V2 : DEIXIS_LAYOUT_KINECT_V1;
  enum { W = 512, H = 424 };
  const float fx = 365.0f, fy = 365.0f, cx = 256.0f, cy = 212.0f;
  static uint16_t floor_image[W * H];
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double z = v > cy ? floor_depth * fy / (v - cy) : 0; /* y = (cy - v) z / fy = -H */
      floor_image[v * W + u] = z >= 0.5 && z <= 4.5 ? (uint16_t)(z * 1000 + 0.5) : 0;
    }
  const int64_t start = now_ns(), t0 = frames[0].t_ns;
  for (size_t i = 0; i < nframes; ++i) {
    const frame* fr = &frames[i];
    sleep_until(start + (int64_t)((double)(fr->t_ns - t0) / speed));
    deixis_body b = {fr->t_ns,
                     fr->id,
                     fr->tracked,
                     layout,
                     DEIXIS_AXES_KINECT,
                     1.0f,
                     fr->joints,
                     fr->joint_count,
                     fr->has_face ? &fr->face : NULL};
    if (floor_depth > 0 && i % 6 == 0 &&
        deixis_tracker_publish_depth(t, fr->t_ns, W, H, fx, fy, cx, cy, floor_image, error,
                                     sizeof error) != 0) {
      fprintf(stderr, "replay_tracker: depth %zu: %s\n", i, error);
      deixis_tracker_close(t);
      return 1;
    }
    if (deixis_tracker_publish_body(t, &b, error, sizeof error) != 0) {
      fprintf(stderr, "replay_tracker: frame %zu: %s\n", i, error);
      deixis_tracker_close(t);
      return 1;
    }
  }
  printf("replay_tracker: %zu frames of %s published in %.2f s\n", nframes, file,
         (now_ns() - start) / 1e9);
  deixis_tracker_close(t);
  free(frames);
  return 0;
}
