// Stand-alone `egp_convert` for converter development; `egopose convert` is the product entry.
#include <string>
#include <vector>

#include "converter/convert_command.h"

int main(int argc, char** argv) {
  std::vector<char*> args;
  static char name[] = "convert";
  args.push_back(name);
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  return egp::convert_command_main(static_cast<int>(args.size()), args.data());
}
