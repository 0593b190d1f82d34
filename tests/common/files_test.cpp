// write_atomically: the reader sees the old file or the new one, never a part; a file that
// cannot be written is named in the error and the old one stays.
#include "common/files.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <unistd.h>

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("write_atomically replaces a file whole and leaves no temporary behind", "[files]") {
  const auto dir = std::filesystem::temp_directory_path() / ("gs-files-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "best.json";
  gs::files::write_atomically(path, "{\"fitness\": 1}\n");
  CHECK(read(path) == "{\"fitness\": 1}\n");
  gs::files::write_atomically(path, std::string(100000, 'x'));
  CHECK(read(path) == std::string(100000, 'x'));
  CHECK_FALSE(std::filesystem::exists(dir / "best.json.tmp"));

  // a folder where the file should go: the rename fails, the error names the file, the folder stays
  std::filesystem::create_directories(dir / "taken" / "inner");
  CHECK_THROWS_WITH(gs::files::write_atomically(dir / "taken", "text"), Catch::Contains("taken"));
  CHECK(std::filesystem::is_directory(dir / "taken" / "inner"));
  // a folder that does not exist: nothing can be written, the error names it
  CHECK_THROWS_WITH(gs::files::write_atomically(dir / "no" / "such" / "file", "text"), Catch::Contains("no/such/file"));
  std::filesystem::remove_all(dir);
}
