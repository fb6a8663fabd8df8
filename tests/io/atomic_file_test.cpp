#include "endure/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "support/temp_dir.hpp"

namespace endure {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public test::TempDirTest {
 protected:
  AtomicFileTest() : TempDirTest("endure_atomic_") {}
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
};

TEST_F(AtomicFileTest, WritesTheExactContents) {
  const fs::path p = dir_ / "out.toml";
  const std::string contents = std::string("line 1\n\0binary\xff", 15) + std::string(100000, 'x');
  write_file_atomically(p.string(), contents);
  EXPECT_EQ(read(p), contents);
  EXPECT_EQ(entries(), 1u);  // no temporary file left behind
}

TEST_F(AtomicFileTest, ReplacesAnExistingFileWhole) {
  const fs::path p = dir_ / "summary.json";
  write_file_atomically(p.string(), std::string(5000, 'a'));
  write_file_atomically(p.string(), "short");
  EXPECT_EQ(read(p), "short");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFileTest, WritesEmptyContents) {
  const fs::path p = dir_ / "empty";
  write_file_atomically(p.string(), "");
  ASSERT_TRUE(fs::exists(p));
  EXPECT_EQ(fs::file_size(p), 0u);
}

TEST_F(AtomicFileTest, MissingDirectoryThrowsNamingThePath) {
  const std::string p = (dir_ / "no_such_dir" / "x.csv").string();
  try {
    write_file_atomically(p, "data");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST_F(AtomicFileTest, FailedRenameLeavesTargetAndNoTemporary) {
  // A non-empty directory cannot be replaced by a file: the rename fails after the write.
  const fs::path target = dir_ / "occupied";
  fs::create_directories(target / "inner");
  EXPECT_THROW(write_file_atomically(target.string(), "data"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(target / "inner"));
  EXPECT_EQ(entries(), 1u);
}

}  // namespace
}  // namespace endure
