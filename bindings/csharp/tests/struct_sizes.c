/* Prints sizeof of the C API's structs as the C compiler lays them out, for the binding's test:
 * options frame camera result stats. */
#include <stdio.h>

#include "platform/egopose.h"

int main(void) {
  printf("%zu %zu %zu %zu %zu\n", sizeof(egopose_options_t), sizeof(egopose_frame_t), sizeof(egopose_camera_t),
         sizeof(egopose_result_t), sizeof(egopose_stats_t));
  return 0;
}
