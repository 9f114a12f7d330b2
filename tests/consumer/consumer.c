/* An app's first use of egopose: create an engine from a model file, estimate one synthetic
 * NV12 frame, read the pose, and see a clear error for a missing file.
 *   consumer MODEL.egp      exit 0 when every step behaved */
#include <egopose.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char* what, const char* detail) {
  fprintf(stderr, "consumer: %s: %s\n", what, detail ? detail : "");
  return 1;
}

int main(int argc, char** argv) {
  enum { kWidth = 896, kHeight = 504 };
  egopose_engine_t* engine = NULL;
  egopose_frame_t frame;
  egopose_result_t result;
  unsigned char* pixels;
  size_t size = (size_t)kWidth * kHeight * 3 / 2, i;
  egopose_status_t st;
  int k;

  if (argc != 2) return fail("usage", "consumer MODEL.egp");
  if (egopose_api_version() != EGOPOSE_API_VERSION) return fail("api version", "header and library disagree");

  st = egopose_engine_create_from_file("no/such/model.egp", NULL, &engine);
  if (st != EGOPOSE_STATUS_IO_ERROR || engine != NULL) return fail("missing file", "not an IO error");
  if (!strstr(egopose_thread_last_error(), "no/such/model.egp")) return fail("missing file", "message does not name it");

  st = egopose_engine_create_from_file(argv[1], NULL, &engine);
  if (st != EGOPOSE_STATUS_OK) return fail("create", egopose_thread_last_error());

  pixels = (unsigned char*)malloc(size);
  if (!pixels) return fail("malloc", "");
  for (i = 0; i < size; ++i) pixels[i] = (unsigned char)((i * 2654435761u) >> 24);
  egopose_frame_init(&frame);
  st = egopose_frame_from_buffer(EGOPOSE_FORMAT_NV12, kWidth, kHeight, 0, pixels, size, &frame);
  if (st != EGOPOSE_STATUS_OK) return fail("frame", egopose_thread_last_error());
  egopose_result_init(&result);
  st = egopose_engine_estimate(engine, &frame, &result);
  if (st != EGOPOSE_STATUS_OK) return fail("estimate", egopose_engine_last_error(engine));
  if (result.crop[2] <= 0 || result.inference_ms <= 0) return fail("estimate", "no crop or no inference time");
  for (k = 0; k < 3; ++k) {
    if (!isfinite(result.rotation[k]) || !isfinite(result.translation[k])) return fail("estimate", "non-finite pose");
  }
  printf("consumer: detected %d, score %.4f, crop %d px, inference %.2f ms\n", result.detected, result.score,
         result.crop[2], result.inference_ms);

  frame.width = kWidth - 1; /* odd NV12 width: refused with a message */
  st = egopose_engine_estimate(engine, &frame, &result);
  if (st != EGOPOSE_STATUS_INVALID_ARGUMENT) return fail("bad frame", "accepted an odd NV12 width");
  egopose_engine_destroy(engine);
  free(pixels);
  printf("consumer: ok\n");
  return 0;
}
