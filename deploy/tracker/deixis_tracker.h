/* deixis tracker bridge: feed a running deixis system with skeletons and depth images from any
 * body tracker (Azure Kinect / Orbbec body tracking, OpenNI/NiTE, Kinect v1 or v2, an RGB-D pose
 * estimator), from C, C++, Python (ctypes) or C# (P/Invoke).
 *
 * The bridge publishes BodyFrame and DepthFrame messages on the system's DDS topics (by default
 * `tracker.body` and `tracker.depth`), which the profile declares under `external:` and wires to
 * depth_ingest's `tracker_body` and `tracker_depth` with `source: external` (profiles/tracker.yaml,
 * docs/tracker.md). Link with -ldeixis_tracker; nothing else of deixis is needed.
 *
 * Conventions
 *  - Joints: in the layout the tracker gives (deixis_layout), each with a confidence in [0, 1]:
 *    0 (or a non-finite coordinate) not seen, below 0.5 inferred, 0.5 and above tracked. Kinect
 *    v2's TrackingState: NotTracked 0, Inferred 0.25, Tracked 1. Azure Kinect's confidence level:
 *    NONE 0, LOW 0.25, MEDIUM and HIGH 1. Left and right are the person's own.
 *  - Frame and units: DEIXIS_AXES_KINECT is Kinect's camera space (+x to the sensor's left, +y up,
 *    +z forward out of the sensor); DEIXIS_AXES_OPTICAL the optical frame of OpenCV, the Azure
 *    Kinect and Orbbec SDKs (+x right, +y down, +z forward). `metres_per_unit`: 1 for metres
 *    (Kinect SDKs), 0.001 for millimetres (Azure Kinect, Orbbec). Positions are in the depth
 *    camera's frame, whose depth images you feed.
 *  - Time: `sensor_time_ns` is the tracker's own time of the frame (any monotonic clock of its own,
 *    nanoseconds, growing): deixis resamples the stream onto its 30 Hz by it, so a 15 Hz or
 *    irregular tracker is handled at its real rate. Frames must come in time order.
 *  - Not tracked: a body lost by the tracker is a frame with `tracked = 0` (its joints are
 *    ignored); no frame at all for the profile's `lost_after_ms` is reported as "sensor lost".
 *  - Depth: width x height values in millimetres, row-major, 0 where nothing was measured, with
 *    the depth camera's pinhole intrinsics in pixels. At most 512 KiB of message: 512 x 424 or
 *    640 x 400 images (a 640 x 480 image needs a profile whose depth topics allow it).
 *
 * Every function returns 0 on success and -1 on failure, with a message in `error` (when it is
 * not NULL; truncated to `error_size`). One handle may be used from several threads.
 */
#ifndef DEIXIS_TRACKER_H
#define DEIXIS_TRACKER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DEIXIS_TRACKER_API_VERSION 1

typedef enum deixis_layout {
  DEIXIS_LAYOUT_KINECT_V1 = 0, /* 20 joints, Kinect SDK 1.x order (HipCenter 0 ... FootRight 19) */
  DEIXIS_LAYOUT_KINECT_V2 = 1, /* 25 joints, Kinect v2 JointType order */
  DEIXIS_LAYOUT_AZURE_KINECT = 2, /* 32 joints, k4abt_joint_id_t (also Orbbec body tracking) */
  DEIXIS_LAYOUT_COCO17 = 3,       /* 17 COCO keypoints lifted to 3D */
  DEIXIS_LAYOUT_MEDIAPIPE33 = 4   /* 33 MediaPipe Pose landmarks, in the camera's frame */
} deixis_layout;

typedef enum deixis_axes {
  DEIXIS_AXES_KINECT = 0, /* +x sensor's left, +y up, +z forward */
  DEIXIS_AXES_OPTICAL = 1 /* +x right, +y down, +z forward */
} deixis_axes;

typedef struct deixis_tracker_config {
  uint32_t domain;         /* the profile's transport.domain (default 0) */
  const char* system;      /* transport.system, the topic prefix (default "deixis") */
  const char* address;     /* this host's address on the system's network (default 127.0.0.1) */
  const char* peers;       /* the system's hosts' addresses, comma-separated (default: address) */
  const char* body_topic;  /* default "tracker.body" */
  const char* depth_topic; /* default "tracker.depth" */
  int shared_memory;       /* 1 (default): iceoryx shared memory when its RouDi runs here */
  int remote;              /* 1: deixis reads the topics on another host (the profile's external
                              topic has another host than the process that reads it) */
} deixis_tracker_config;

typedef struct deixis_joint {
  float x, y, z;
  float confidence;
} deixis_joint;

typedef struct deixis_face {
  int tracked; /* 0: no face this frame */
  float pitch_deg, yaw_deg, roll_deg;
} deixis_face;

typedef struct deixis_body {
  int64_t sensor_time_ns;
  uint64_t body_id;
  int tracked;
  deixis_layout layout;
  deixis_axes axes;
  float metres_per_unit;
  const deixis_joint* joints; /* exactly the layout's count */
  int joint_count;
  const deixis_face* face; /* NULL: no face tracker */
} deixis_body;

typedef struct deixis_tracker deixis_tracker;

/* The defaults above. */
void deixis_tracker_config_init(deixis_tracker_config* config);
/* Joins the system's DDS domain and creates the writers; NULL on failure. */
deixis_tracker* deixis_tracker_open(const deixis_tracker_config* config, char* error,
                                    size_t error_size);
/* Waits until deixis reads the body topic (1), or `timeout_ms` passed (0); -1 on error. */
int deixis_tracker_wait_for_readers(deixis_tracker* tracker, int timeout_ms);
/* Publishes one body. */
int deixis_tracker_publish_body(deixis_tracker* tracker, const deixis_body* body, char* error,
                                size_t error_size);
/* Publishes one depth image. */
int deixis_tracker_publish_depth(deixis_tracker* tracker, int64_t sensor_time_ns, uint32_t width,
                                 uint32_t height, float fx, float fy, float cx, float cy,
                                 const uint16_t* depth_mm, char* error, size_t error_size);
/* Kinect v2's face rotation quaternion as the angles deixis uses (the SDK sample's conversion);
 * an all-zero quaternion is no face. */
void deixis_face_from_quaternion(float x, float y, float z, float w, deixis_face* out);
/* Leaves the domain (deixis then sees the writer lost) and frees the handle; NULL is fine. */
void deixis_tracker_close(deixis_tracker* tracker);
/* "deixis tracker bridge <API version>" */
const char* deixis_tracker_version(void);

#ifdef __cplusplus
}
#endif

#endif /* DEIXIS_TRACKER_H */
