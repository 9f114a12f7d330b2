/* egopose.h: the stable C ABI of the egopose runtime (drill 6DoF pose + 21 hand joints from one
 * camera frame), for the UWP app (P/Invoke) and any other C caller.
 *
 * Conventions
 *  - Every function returns an egopose_status_t (or a value that cannot fail). Nothing throws or
 *    aborts across this boundary; C++ exceptions are caught inside and become
 *    EGOPOSE_STATUS_INTERNAL or EGOPOSE_STATUS_OUT_OF_MEMORY.
 *  - Handles are opaque (egopose_engine_t*). Out-parameters end in _out and are written only on
 *    success.
 *  - Structs passed in or out start with `struct_size`: set it to sizeof(the struct) (the *_init
 *    functions do). The library reads or writes at most struct_size bytes, so a caller built
 *    against a newer, larger version of a struct works with an older library and vice versa
 *    (fields are only ever appended). Any struct_size at least version 1's (the end of the
 *    struct's last version-1 field) is accepted; a smaller one is rejected.
 *  - Integers are fixed-size; enums are passed as int32_t. Units: pixels, metres, radians, ms.
 *  - Errors: egopose_engine_last_error() gives the message of the most recent failed call on an
 *    engine; egopose_thread_last_error() the one of the most recent failed call without an engine
 *    (create, frame_from_buffer) on the calling thread.
 *
 * Thread-safety, per function, is stated below. In short: an engine may be used from several
 *  threads; submit is for one producer thread at a time; results may be read from any thread.
 */
#ifndef EGOPOSE_H_
#define EGOPOSE_H_

#include <stddef.h>
#include <stdint.h>

/* egopose.dll exports the functions (EGOPOSE_BUILDING_DLL) and its users import them; code that
 * links the static library instead defines EGOPOSE_STATIC. */
#if defined(_WIN32)
#if defined(EGOPOSE_BUILDING_DLL)
#define EGOPOSE_API __declspec(dllexport)
#elif defined(EGOPOSE_STATIC)
#define EGOPOSE_API
#else
#define EGOPOSE_API __declspec(dllimport)
#endif
#else
#define EGOPOSE_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define EGOPOSE_API_VERSION 1

typedef int32_t egopose_status_t;
#define EGOPOSE_STATUS_OK 0
#define EGOPOSE_STATUS_INVALID_ARGUMENT 1 /* a null pointer, a bad frame, option or camera */
#define EGOPOSE_STATUS_INVALID_MODEL 2    /* the model file is corrupt or lacks what post-processing needs */
#define EGOPOSE_STATUS_UNSUPPORTED 3      /* valid, but not implemented */
#define EGOPOSE_STATUS_IO_ERROR 4         /* a file could not be read */
#define EGOPOSE_STATUS_OUT_OF_MEMORY 5
#define EGOPOSE_STATUS_INTERNAL 6         /* a bug or a failure of a dependency */
#define EGOPOSE_STATUS_NO_RESULT 7        /* no asynchronous result yet (or the wait timed out) */
#define EGOPOSE_STATUS_BUSY 8             /* submit() is already running on another thread */

/* Pixel formats (egopose_frame_t.format). */
#define EGOPOSE_FORMAT_NV12 0 /* Y plane, then interleaved UV at half resolution; even width/height */
#define EGOPOSE_FORMAT_I420 1 /* Y, U, V planes; U and V at half resolution; even width/height */
#define EGOPOSE_FORMAT_BGRA8 2
#define EGOPOSE_FORMAT_BGR8 3
#define EGOPOSE_FORMAT_RGB8 4

/* Decoding modes (egopose_options_t.decode_mode). */
#define EGOPOSE_DECODE_CONSISTENT 0 /* the real camera, corrected for the crop offset and scale */
#define EGOPOSE_DECODE_ORIGINAL 1   /* the original workstation decoding (480/480/128/128, 1000, 1) */

/* Arithmetic precision (egopose_options_t.precision). Inputs and results are float32 always. */
#define EGOPOSE_PRECISION_AUTO 0 /* fp16 where the CPU has FP16 arithmetic and the model stores fp16 weights */
#define EGOPOSE_PRECISION_FP32 1 /* fp32 (fp16 weights are widened when the engine is created) */
#define EGOPOSE_PRECISION_FP16 2 /* fp16 arithmetic; create fails (UNSUPPORTED) on a CPU without it */

typedef struct egopose_engine egopose_engine_t;

/* A camera frame. The engine reads the pixels during the call only (submit copies them). */
typedef struct egopose_frame {
  uint32_t struct_size; /* sizeof(egopose_frame_t) */
  int32_t format;       /* EGOPOSE_FORMAT_* */
  int32_t width;
  int32_t height;
  const void* planes[3]; /* NV12: Y, UV; I420: Y, U, V; packed formats: planes[0] */
  int32_t strides[3];    /* bytes per row of each plane */
  uint64_t plane_bytes[3]; /* readable bytes at each plane; 0 = unchecked */
  int64_t timestamp_ns;  /* any clock; returned with the result */
} egopose_frame_t;

/* Camera intrinsics at the frame's resolution (OpenCV convention: pixel centres at integers). */
typedef struct egopose_camera {
  uint32_t struct_size;
  double fx, fy, cx, cy;
  double tz_scale; /* the network's depth unit factor; 1000 for the published model */
} egopose_camera_t;

typedef struct egopose_options {
  uint32_t struct_size;
  int32_t threads;           /* inference threads: 0 = one per available core (default), or 1..64,
                                capped at the available cores; fixed at create */
  float score_threshold;     /* default 0.79 (kDefaultScoreThreshold, docs/syndrill.md) */
  float nms_iou;             /* default 0.5 */
  int32_t max_detections;    /* after NMS, default 10 */
  int32_t decode_mode;       /* EGOPOSE_DECODE_*, default CONSISTENT */
  int32_t crop_size;         /* square crop side in frame pixels; 0 = automatic */
  int32_t tracking;          /* 1: the crop follows the drill (default); 0: always the centre crop */
  float tracking_smoothing;  /* (0,1], default 0.6 */
  float tracking_margin;     /* [0,0.45], default 0.1 */
  int32_t tracking_lost_frames; /* misses before falling back to the centre crop, default 3 */
  int32_t tracking_adapt_size;  /* 1: the crop side follows the box; default 0 */
  int32_t filter;               /* 1: One-Euro filter on the pose; default 0 */
  double filter_min_cutoff;     /* Hz, default 1 */
  double filter_beta_translation; /* default 4 */
  double filter_beta_rotation;    /* default 0.3 */
  double filter_d_cutoff;         /* Hz, default 1 */
  /* Appended after version 1 (a version-1 struct_size gets the default): */
  int32_t precision;              /* EGOPOSE_PRECISION_*, default AUTO; fixed at create */
} egopose_options_t;

/* One frame's result. Filled by estimate/latest_result; read the fields freely afterwards. */
typedef struct egopose_result {
  uint32_t struct_size;
  int32_t detected;          /* 1 when a detection passed the score threshold; else the pose is zero */
  float score;
  float rotation[3];         /* Rodrigues vector, rad (model -> camera) */
  float rotation_matrix[9];  /* row-major */
  float translation[3];      /* metres, OpenCV camera axes (x right, y down, z forward) */
  float box[4];              /* x1, y1, x2, y2, frame pixels (original decoding: input px / image_scale + crop offset) */
  float hand[63];            /* 21 joints x (x, y, z), metres */
  int32_t crop[3];           /* x, y, side of the crop the network saw */
  int32_t detection_count;
  double pre_ms, inference_ms, post_ms;
  uint64_t frame_id;         /* submit order (from 1) for async results; call count for sync ones */
  int64_t timestamp_ns;      /* the frame's timestamp */
  uint8_t message[24];       /* the original's 24-byte pose message (6 x float32 LE: r rad, t m) */
} egopose_result_t;

typedef struct egopose_stats {
  uint32_t struct_size;
  uint64_t submitted, processed, dropped, failed;
} egopose_stats_t;

/* Version and messages. Thread-safe; the strings are static. */
EGOPOSE_API int32_t egopose_api_version(void);
/* One line for the app's log: library version, git commit, the kernels' ISA in use, the XNNPACK
 * build and the CPU features it dispatches on (neon, fp16arith, dot), e.g. on a HoloLens 2, which
 * has no dot product: "egopose 0.1.0 (git 1a2b3c4); kernels neon; XNNPACK ae108ef (source build,
 * C kernels); cpu neon fp16arith". Thread-safe; static string. */
EGOPOSE_API const char* egopose_version(void);
EGOPOSE_API const char* egopose_status_string(egopose_status_t status);

/* Fill a struct with defaults and its struct_size. Thread-safe. Null is ignored. */
EGOPOSE_API void egopose_options_init(egopose_options_t* options);
EGOPOSE_API void egopose_frame_init(egopose_frame_t* frame);
EGOPOSE_API void egopose_result_init(egopose_result_t* result);

/* Describe a frame held in one buffer with its planes back to back (NV12: Y then UV; I420: Y,
 * U, V with chroma stride = stride/2). stride 0 = tightly packed. Fails with INVALID_ARGUMENT
 * when `size` is smaller than the layout needs, or for odd 4:2:0 dimensions (message in
 * egopose_thread_last_error()). Thread-safe. */
EGOPOSE_API egopose_status_t egopose_frame_from_buffer(int32_t format, int32_t width, int32_t height, int32_t stride,
                                                       const void* data, size_t size, egopose_frame_t* frame_out);

/* Create an engine from a .egp file or a buffer holding one (copied; free it afterwards).
 * options may be NULL for the defaults. Loads and checks the model, prepares the session.
 * Thread-safe (each call creates an independent engine). On failure *engine_out is untouched
 * and egopose_thread_last_error() names the problem. */
EGOPOSE_API egopose_status_t egopose_engine_create_from_file(const char* path, const egopose_options_t* options,
                                                             egopose_engine_t** engine_out);
EGOPOSE_API egopose_status_t egopose_engine_create_from_buffer(const void* data, size_t size,
                                                               const egopose_options_t* options,
                                                               egopose_engine_t** engine_out);
/* The message of the most recent failed call without an engine on this thread (create,
 * frame_from_buffer); "" if the last such call succeeded. Valid until the next such call. */
EGOPOSE_API const char* egopose_thread_last_error(void);

/* Stops the worker (a frame in progress finishes first) and frees everything. NULL is a no-op.
 * Not concurrent with any other call on the same engine. */
EGOPOSE_API void egopose_engine_destroy(egopose_engine_t* engine);

/* The message of the most recent failed call on this engine, from any thread ("" if none).
 * Thread-safe; the pointer is valid on the calling thread until its next call of this function. */
EGOPOSE_API const char* egopose_engine_last_error(egopose_engine_t* engine);

/* Configuration. Thread-safe; waits for the frame in progress, applies from the next frame.
 * set_options cannot change `threads`. set_camera sets the real camera (CONSISTENT mode; until
 * then the HoloLens 2 PV camera at 896x504 is assumed, scaled to other frame sizes).
 * set_original_camera sets the 6-vector ORIGINAL mode decodes with (fx fy px py tz_scale
 * image_scale). reset forgets the tracked crop and the filter state. */
EGOPOSE_API egopose_status_t egopose_engine_set_options(egopose_engine_t* engine, const egopose_options_t* options);
EGOPOSE_API egopose_status_t egopose_engine_get_options(egopose_engine_t* engine, egopose_options_t* options_out);
EGOPOSE_API egopose_status_t egopose_engine_set_camera(egopose_engine_t* engine, const egopose_camera_t* camera);
EGOPOSE_API egopose_status_t egopose_engine_set_original_camera(egopose_engine_t* engine, const double params[6]);
EGOPOSE_API egopose_status_t egopose_engine_reset(egopose_engine_t* engine);
/* Network input side S (256 for the published model). Thread-safe. */
EGOPOSE_API egopose_status_t egopose_engine_input_size(egopose_engine_t* engine, int32_t* size_out);

/* Synchronous: pre-process, infer and decode this frame now. Thread-safe; serialized with the
 * asynchronous worker (waits for its frame in progress). */
EGOPOSE_API egopose_status_t egopose_engine_estimate(egopose_engine_t* engine, const egopose_frame_t* frame,
                                                     egopose_result_t* result_out);

/* Asynchronous: copy the frame for the worker thread (started on the first call) and return at
 * once; it never waits for an inference. The newest frame wins: a frame the worker has not
 * started yet is replaced (counted in stats.dropped). For one producer thread at a time: a
 * concurrent second caller gets EGOPOSE_STATUS_BUSY. frame_id_out may be NULL. */
EGOPOSE_API egopose_status_t egopose_engine_submit(egopose_engine_t* engine, const egopose_frame_t* frame,
                                                   uint64_t* frame_id_out);
/* The newest asynchronous result; EGOPOSE_STATUS_NO_RESULT before the first. Thread-safe. */
EGOPOSE_API egopose_status_t egopose_engine_latest_result(egopose_engine_t* engine, egopose_result_t* result_out);
/* Waits up to timeout_ms for a result of a frame with id >= min_frame_id; NO_RESULT on timeout.
 * Thread-safe. */
EGOPOSE_API egopose_status_t egopose_engine_wait_result(egopose_engine_t* engine, uint64_t min_frame_id,
                                                        int32_t timeout_ms, egopose_result_t* result_out);
EGOPOSE_API egopose_status_t egopose_engine_stats(egopose_engine_t* engine, egopose_stats_t* stats_out);

/* The 24-byte pose message of a result (zeros when not detected). Thread-safe. */
EGOPOSE_API egopose_status_t egopose_pose_message(const egopose_result_t* result, uint8_t message_out[24]);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* EGOPOSE_H_ */
