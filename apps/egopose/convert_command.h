// `egopose convert MODEL.onnx -o MODEL.egp [--dump]`. argv[0] is "convert"; main.cc dispatches
// to this, and the converter tests call it. Returns the process exit code: 0 ok, 1 conversion
// failed, 2 usage error.
#pragma once

namespace egp {

int convert_command_main(int argc, char** argv);

}  // namespace egp
