// Output files written to a temporary beside the target and renamed into place.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_util.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/kernels/error.hpp"

namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}
}  // namespace

TEST_CASE("atomic file: the target appears whole on commit, and is untouched without it", "[unit]") {
  const auto dir = vantage::test::scratchDir("atomic-file");
  const fs::path target = dir / "out.txt";
  vantage::io::writeFileAtomically(target.string(), "first\n");
  CHECK(slurp(target) == "first\n");
  CHECK(entries(dir) == 1);  // no temporary left behind
  {
    vantage::io::AtomicFile f(target.string());
    f.stream() << "second, half writ";
    CHECK(slurp(target) == "first\n");  // a reader meanwhile sees the old file whole
    CHECK(entries(dir) == 2);
  }  // abandoned: an exception, say
  CHECK(slurp(target) == "first\n");
  CHECK(entries(dir) == 1);
  {
    vantage::io::AtomicFile f(target.string());
    f.stream() << "second\n";
    f.commit();
  }
  CHECK(slurp(target) == "second\n");
  CHECK(entries(dir) == 1);
  // A directory that does not exist: the error names the target.
  try {
    vantage::io::writeFileAtomically((dir / "missing" / "x.txt").string(), "x");
    FAIL("no error");
  } catch (const vantage::FileError& e) {
    CHECK_THAT(e.what(), Catch::Contains("missing/x.txt"));
  }
}
