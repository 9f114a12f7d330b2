/* The C ABI from C99, using nothing but egopose.h: argument and frame errors, a bad model path,
 * a model post-processing cannot use, and real estimates (sync and async) on the test network
 * and, when it has been converted, on the exported pose network.
 *   egopose_capi_test TEST_INPUTS_DIR [REAL_MODEL.egp]
 * Exit code 0 when every check passed; each failure is printed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/egopose.h"

static int g_failures = 0;
static int g_checks = 0;

#define CHECK(cond)                                                           \
  do {                                                                        \
    ++g_checks;                                                               \
    if (!(cond)) {                                                            \
      ++g_failures;                                                           \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                         \
  } while (0)

static int contains(const char* text, const char* needle) { return text && strstr(text, needle) != NULL; }

static unsigned char* read_file(const char* path, size_t* size_out) {
  FILE* f = fopen(path, "rb");
  unsigned char* data;
  long n;
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fseek(f, 0, SEEK_SET);
  data = (unsigned char*)malloc(n > 0 ? (size_t)n : 1);
  if (data && fread(data, 1, (size_t)n, f) != (size_t)n) {
    free(data);
    data = NULL;
  }
  fclose(f);
  *size_out = (size_t)n;
  return data;
}

static void test_without_engine(const char* dir) {
  egopose_options_t options;
  egopose_engine_t* engine = NULL;
  egopose_frame_t frame;
  unsigned char small[16];
  char path[4096];
  egopose_status_t st;

  CHECK(egopose_api_version() == EGOPOSE_API_VERSION);
  CHECK(strcmp(egopose_status_string(EGOPOSE_STATUS_OK), "ok") == 0);
  CHECK(strcmp(egopose_status_string(12345), "unknown status") == 0);
  egopose_options_init(&options);
  CHECK(options.struct_size == sizeof options);
  CHECK(options.threads == 0); /* one thread per available core */
  CHECK(options.score_threshold == 0.79f); /* kDefaultScoreThreshold, chosen on the shipped model */
  CHECK(options.nms_iou == 0.5f);
  CHECK(options.decode_mode == EGOPOSE_DECODE_CONSISTENT);
  egopose_options_init(NULL); /* ignored */

  /* Bad model path: an I/O error with a message naming the file. */
  st = egopose_engine_create_from_file("/nonexistent/dir/model.egp", NULL, &engine);
  CHECK(st == EGOPOSE_STATUS_IO_ERROR);
  CHECK(engine == NULL);
  CHECK(contains(egopose_thread_last_error(), "/nonexistent/dir/model.egp"));
  CHECK(egopose_engine_create_from_file(NULL, NULL, &engine) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(egopose_engine_create_from_buffer(NULL, 0, NULL, &engine) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  memset(small, 0x42, sizeof small);
  st = egopose_engine_create_from_buffer(small, sizeof small, NULL, &engine);
  CHECK(st != EGOPOSE_STATUS_OK);
  CHECK(engine == NULL);
  CHECK(strlen(egopose_thread_last_error()) > 0);

  /* A model whose regression head has the wrong anchor count. */
  snprintf(path, sizeof path, "%s/pose_test_graph_short_head.egp", dir);
  st = egopose_engine_create_from_file(path, NULL, &engine);
  CHECK(st == EGOPOSE_STATUS_INVALID_MODEL);
  CHECK(contains(egopose_thread_last_error(), "regression"));
  CHECK(engine == NULL);

  /* Options: a bad value, a struct_size from nowhere. */
  snprintf(path, sizeof path, "%s/pose_test_graph.egp", dir);
  options.threads = 65;
  CHECK(egopose_engine_create_from_file(path, &options, &engine) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_thread_last_error(), "threads"));
  egopose_options_init(&options);
  options.struct_size = 8;
  CHECK(egopose_engine_create_from_file(path, &options, &engine) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_thread_last_error(), "struct_size"));
  CHECK(egopose_engine_create_from_file(path, NULL, NULL) == EGOPOSE_STATUS_INVALID_ARGUMENT);

  /* Frames from buffers: too small, odd NV12, unknown format, null output. */
  CHECK(egopose_frame_from_buffer(EGOPOSE_FORMAT_NV12, 896, 504, 0, small, sizeof small, &frame) ==
        EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_thread_last_error(), "needs 677376 bytes"));
  CHECK(egopose_frame_from_buffer(EGOPOSE_FORMAT_NV12, 895, 504, 0, small, 1000000, &frame) ==
        EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_thread_last_error(), "even"));
  CHECK(egopose_frame_from_buffer(77, 8, 8, 0, small, sizeof small, &frame) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(egopose_frame_from_buffer(EGOPOSE_FORMAT_RGB8, 2, 2, 0, small, sizeof small, NULL) ==
        EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(egopose_frame_from_buffer(EGOPOSE_FORMAT_RGB8, 2, 2, 0, small, sizeof small, &frame) == EGOPOSE_STATUS_OK);
  CHECK(frame.strides[0] == 6);

  /* Null engines everywhere. */
  CHECK(egopose_engine_estimate(NULL, &frame, NULL) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(egopose_engine_submit(NULL, &frame, NULL) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(egopose_engine_reset(NULL) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(egopose_pose_message(NULL, NULL) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(strlen(egopose_engine_last_error(NULL)) > 0);
  egopose_engine_destroy(NULL);
}

/* Estimates on a model; `expect_crop` > 0 checks the automatic crop side. */
static void test_engine(const char* model_path, const char* frame_path, int expect_crop) {
  egopose_engine_t* engine = NULL;
  egopose_frame_t frame, bad;
  egopose_result_t result, again;
  egopose_camera_t camera;
  egopose_stats_t stats;
  egopose_options_t options;
  unsigned char message[24];
  unsigned char* pixels;
  size_t size = 0;
  uint64_t id = 0;
  int32_t input_size = 0;
  int i;
  egopose_status_t st;

  pixels = read_file(frame_path, &size);
  CHECK(pixels != NULL);
  if (!pixels) return;
  st = egopose_engine_create_from_file(model_path, NULL, &engine);
  CHECK(st == EGOPOSE_STATUS_OK);
  if (st != EGOPOSE_STATUS_OK) {
    fprintf(stderr, "create %s: %s\n", model_path, egopose_thread_last_error());
    free(pixels);
    return;
  }
  CHECK(egopose_engine_input_size(engine, &input_size) == EGOPOSE_STATUS_OK);
  CHECK(input_size == 128 || input_size == 256);
  CHECK(egopose_frame_from_buffer(EGOPOSE_FORMAT_NV12, 896, 504, 0, pixels, size, &frame) == EGOPOSE_STATUS_OK);
  frame.timestamp_ns = 424242;

  /* Argument errors, each with a message on the engine. */
  egopose_result_init(&result);
  CHECK(egopose_engine_estimate(engine, NULL, &result) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_engine_last_error(engine), "frame pointer is null"));
  CHECK(egopose_engine_estimate(engine, &frame, NULL) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  bad = frame;
  bad.height = 503; /* odd NV12 dimension */
  CHECK(egopose_engine_estimate(engine, &bad, &result) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_engine_last_error(engine), "even"));
  bad = frame;
  bad.strides[0] = 100; /* stride below the width */
  CHECK(egopose_engine_estimate(engine, &bad, &result) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_engine_last_error(engine), "stride 100"));
  bad = frame;
  bad.plane_bytes[1] = 1000; /* the UV plane is too small for its stride and rows */
  CHECK(egopose_engine_estimate(engine, &bad, &result) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_engine_last_error(engine), "UV plane"));
  bad = frame;
  bad.planes[1] = NULL;
  CHECK(egopose_engine_submit(engine, &bad, NULL) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  bad = frame;
  bad.struct_size = 4;
  CHECK(egopose_engine_estimate(engine, &bad, &result) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  result.struct_size = 16;
  CHECK(egopose_engine_estimate(engine, &frame, &result) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_engine_last_error(engine), "egopose_result_t.struct_size"));
  memset(&camera, 0, sizeof camera);
  camera.struct_size = sizeof camera;
  camera.fx = 687.7;
  camera.fy = NAN;
  camera.cx = 435.9;
  camera.cy = 242.5;
  camera.tz_scale = 1000;
  CHECK(egopose_engine_set_camera(engine, &camera) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  CHECK(contains(egopose_engine_last_error(engine), "focal"));
  CHECK(egopose_engine_set_camera(engine, NULL) == EGOPOSE_STATUS_INVALID_ARGUMENT);
  egopose_result_init(&again);
  CHECK(egopose_engine_latest_result(engine, &again) == EGOPOSE_STATUS_NO_RESULT);

  /* A real synchronous estimate. */
  camera.fy = 688.9;
  CHECK(egopose_engine_set_camera(engine, &camera) == EGOPOSE_STATUS_OK);
  egopose_options_init(&options);
  CHECK(egopose_engine_get_options(engine, &options) == EGOPOSE_STATUS_OK);
  options.tracking = 0;
  CHECK(egopose_engine_set_options(engine, &options) == EGOPOSE_STATUS_OK);
  egopose_result_init(&result);
  st = egopose_engine_estimate(engine, &frame, &result);
  CHECK(st == EGOPOSE_STATUS_OK);
  if (st != EGOPOSE_STATUS_OK) fprintf(stderr, "estimate: %s\n", egopose_engine_last_error(engine));
  CHECK(result.struct_size == sizeof result);
  CHECK(result.timestamp_ns == 424242);
  CHECK(result.pre_ms > 0 && result.inference_ms > 0 && result.post_ms >= 0);
  if (expect_crop > 0) CHECK(result.crop[2] == expect_crop);
  CHECK(result.crop[0] >= 0 && result.crop[0] + result.crop[2] <= 896);
  CHECK(egopose_pose_message(&result, message) == EGOPOSE_STATUS_OK);
  CHECK(memcmp(message, result.message, 24) == 0);
  if (result.detected) {
    float tz;
    CHECK(result.score > 0.5f);
    memcpy(&tz, result.message + 20, 4); /* little-endian host */
    CHECK(tz == result.translation[2]);
    CHECK(fabsf(result.rotation_matrix[0] * result.rotation_matrix[0] + result.rotation_matrix[3] * result.rotation_matrix[3] +
                result.rotation_matrix[6] * result.rotation_matrix[6] - 1.0f) < 1e-4f);
  } else {
    for (i = 0; i < 24; ++i) CHECK(result.message[i] == 0);
  }
  printf("estimate: detected %d score %.4f t (%.4f %.4f %.4f) m, crop %d@(%d,%d), pre %.2f inference %.2f post %.2f ms\n",
         result.detected, result.score, result.translation[0], result.translation[1], result.translation[2],
         result.crop[2], result.crop[0], result.crop[1], result.pre_ms, result.inference_ms, result.post_ms);

  /* Asynchronous: submit a few frames, wait for the last one. */
  for (i = 0; i < 5; ++i) {
    frame.timestamp_ns = 1000 + i;
    CHECK(egopose_engine_submit(engine, &frame, &id) == EGOPOSE_STATUS_OK);
  }
  CHECK(id == 5);
  egopose_result_init(&again);
  CHECK(egopose_engine_wait_result(engine, id, 120000, &again) == EGOPOSE_STATUS_OK);
  CHECK(again.frame_id == 5);
  CHECK(again.timestamp_ns == 1004);
  CHECK(egopose_engine_latest_result(engine, &again) == EGOPOSE_STATUS_OK);
  CHECK(egopose_engine_wait_result(engine, id + 1, 1, &again) == EGOPOSE_STATUS_NO_RESULT);
  memset(&stats, 0, sizeof stats);
  stats.struct_size = sizeof stats;
  CHECK(egopose_engine_stats(engine, &stats) == EGOPOSE_STATUS_OK);
  CHECK(stats.submitted == 5);
  CHECK(stats.processed + stats.dropped <= 5);
  CHECK(stats.processed >= 1);
  CHECK(egopose_engine_reset(engine) == EGOPOSE_STATUS_OK);
  egopose_engine_destroy(engine);
  free(pixels);
}

int main(int argc, char** argv) {
  char model[4096], frame[4096];
  if (argc < 2) {
    fprintf(stderr, "usage: egopose_capi_test TEST_INPUTS_DIR [REAL_MODEL.egp]\n");
    return 2;
  }
  snprintf(model, sizeof model, "%s/pose_test_graph.egp", argv[1]);
  snprintf(frame, sizeof frame, "%s/frame_896x504.nv12", argv[1]);
  test_without_engine(argv[1]);
  test_engine(model, frame, 367); /* the focal-matched crop: S * 688.3 / (480 * S / 256) */
  if (argc > 2) {
    FILE* f = fopen(argv[2], "rb");
    CHECK(f != NULL); /* the real_model ctest fixture converts it: missing is a failure */
    if (f) {
      fclose(f);
      test_engine(argv[2], frame, 367);
    } else {
      fprintf(stderr, "%s is missing: the ctest fixture real_model converts it\n", argv[2]);
    }
  }
  printf("capi_test: %d checks, %d failed\n", g_checks, g_failures);
  return g_failures ? 1 : 0;
}
