// The demo on a rendered sequence with ground truth (tools/syndrill/make_dataset.py --split
// sequence --raw): per frame and in the summary, the pose error against the truth, with the
// tracking crop on and then off.
#pragma once

#include <string>

#include "platform/engine/pose_engine.h"

namespace egp::cli {

// Reads DIR/truth.txt (one line per frame: file, R row-major (9), t metres (3), hand metres (63))
// and the raw 896x504 RGB frames it names; runs up to `frames` of them. With an overlay_dir,
// writes overlay_dir/tracking_{on,off}_NNN.png per frame. Returns the exit code.
int run_truth_sequence(const std::string& model_path, const std::string& dir, const EngineOptions& options,
                       int frames, const std::string& overlay_dir);

}  // namespace egp::cli
