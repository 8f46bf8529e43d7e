// io/file: the up-front output check and whole-or-nothing writes.
#include "io/file.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <string>

#include "base/error.hpp"

using namespace lamina;

namespace {
std::string temp(const char* name) { return std::string(LAMINA_BINARY_DIR) + "/file_" + name; }

// The Error message of f(), "" when it does not throw.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CheckWritable, AcceptsANewOrExistingFileInAWritableDirectory) {
  const std::string path = temp("new.msh");
  std::remove(path.c_str());
  EXPECT_EQ(error_of([&] { io::check_writable(path); }), "");
  {
    io::AtomicFile f(path);
    f.write("x");
    f.commit();
  }
  EXPECT_EQ(error_of([&] { io::check_writable(path); }), "");
  std::remove(path.c_str());
  // No directory part: the working directory.
  EXPECT_EQ(error_of([] { io::check_writable("lamina_file_test_out.msh"); }), "");
}

TEST(CheckWritable, NamesTheMissingDirectory) {
  const std::string dir = temp("no_such_dir");
  const std::string msg = error_of([&] { io::check_writable(dir + "/out.msh"); });
  EXPECT_NE(msg.find(dir + "/out.msh"), std::string::npos) << msg;
  EXPECT_NE(msg.find("directory " + dir), std::string::npos) << msg;
  EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
}

TEST(CheckWritable, RefusesADirectoryAndAFileAsDirectory) {
  const std::string dir = temp("a_dir");
  ::mkdir(dir.c_str(), 0777);
  std::string msg = error_of([&] { io::check_writable(dir); });
  EXPECT_NE(msg.find("is a directory"), std::string::npos) << msg;
  ::rmdir(dir.c_str());

  const std::string file = temp("plain");
  {
    io::AtomicFile f(file);
    f.commit();
  }
  msg = error_of([&] { io::check_writable(file + "/out.msh"); });
  EXPECT_NE(msg.find(file + " is not a directory"), std::string::npos) << msg;
  std::remove(file.c_str());

  EXPECT_NE(error_of([] { io::check_writable(""); }), "");
}

TEST(AtomicFile, LeavesNoTargetWhenNotCommitted) {
  const std::string path = temp("uncommitted.txt");
  std::remove(path.c_str());
  {
    io::AtomicFile f(path);
    f.write("half");
  }
  struct stat st {};
  EXPECT_NE(::stat(path.c_str(), &st), 0) << "an uncommitted write left " << path;
}

TEST(WriteTextFile, WritesTheWholeTextOrNamesTheMissingDirectory) {
  const std::string path = temp("text.json");
  io::write_text_file(path, "{\"a\": 1}\n");
  EXPECT_EQ(io::read_file(path), "{\"a\": 1}\n");
  io::write_text_file(path, "x");  // replaced whole
  EXPECT_EQ(io::read_file(path), "x");
  const std::string missing = temp("no_such_dir") + "/text.json";
  EXPECT_NE(error_of([&] { io::write_text_file(missing, "y"); }).find("no_such_dir"), std::string::npos);
}
