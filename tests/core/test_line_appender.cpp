// LineAppender: every line is in the file (one write) when append returns, before any fdatasync,
// so a killed run keeps every finished trial line; sync() and the periodic sync keep the content.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "rmpbench/core/atomic_file.h"

namespace rmpbench {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rmpbench_line_appender_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string p = (dir / name).string();
  std::filesystem::remove(p);
  return p;
}

TEST(LineAppender, EachLineIsInTheFileWhenAppendReturns) {
  const std::string p = tempPath("a.jsonl");
  LineAppender out(p, /*sync_interval_s=*/1e9);  // never syncs by itself
  std::string expect;
  for (int i = 0; i < 50; ++i) {
    const std::string line = "{\"i\":" + std::to_string(i) + "}";
    out.append(line);
    expect += line + "\n";
    ASSERT_EQ(slurp(p), expect) << "after line " << i;  // read by another descriptor
  }
  out.sync();
  EXPECT_EQ(slurp(p), expect);
}

TEST(LineAppender, SyncingEveryLineAndReopeningAppend) {
  const std::string p = tempPath("b.jsonl");
  {
    LineAppender out(p, 0.0);  // fdatasync after every line
    out.append("one");
    out.append("two");
  }
  LineAppender again(p);
  again.append("three");
  EXPECT_EQ(slurp(p), "one\ntwo\nthree\n");
}

}  // namespace
}  // namespace rmpbench
