// The model mapping opens its file itself (not through base/read_file): a directory and a missing
// file are refused by name, and nothing is mapped.
#include <doctest/doctest.h>

#include <filesystem>

#include "runtime/mapped_file.h"

namespace egp {
namespace {

namespace fs = std::filesystem;

TEST_CASE("MappedFile: a directory and a missing file are refused by name") {
  const fs::path dir = fs::temp_directory_path();
  std::unique_ptr<MappedFile> mapped;
  Status s = MappedFile::open(dir.string(), &mapped);
  CHECK(s.code() == StatusCode::kIoError);
  CHECK(s.message() == "model file '" + dir.string() + "' is a directory (a regular file is needed)");
  CHECK(!mapped);
  const fs::path missing = dir / "egp_mapped_file_test_no_such_model.egp";
  REQUIRE(!fs::exists(missing));
  s = MappedFile::open(missing.string(), &mapped);
  CHECK(s.code() == StatusCode::kIoError);
  CHECK(s.message().find("cannot open model file '" + missing.string() + "': ") == 0);
  CHECK(!mapped);
}

}  // namespace
}  // namespace egp
