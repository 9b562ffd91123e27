// Reading inputs and writing outputs: a directory or device where a file is
// expected is named as such; outputs appear whole or not at all, also when a
// signal ends the program mid-write; symbolic links are written through.
#include "tools/common/atomic_file.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tools/common/tool_error.hpp"

namespace tools {
namespace {

namespace fs = std::filesystem;

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("stickslip_atomic_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  // Names in the folder that look like temporary files.
  std::string Leftovers() const {
    std::string s;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n.find(".tmp.") != std::string::npos) s += n + " ";
    }
    return s;
  }

  fs::path dir_;
};

template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const ToolError& e) {
    return e.what();
  }
  return "";
}

TEST_F(AtomicFileTest, ReadingADirectorySaysSo) {
  // Was "internal error: basic_filebuf::underflow ..." or an empty document.
  EXPECT_CONTAINS(ErrorOf([&] { (void)ReadTextFile(dir_.string()); }),
                  dir_.string() + ": is a directory; expected a file");
  EXPECT_CONTAINS(ErrorOf([&] { (void)ReadBinaryFile(dir_.string()); }), "is a directory; expected a file");
}

TEST_F(AtomicFileTest, ReadingADeviceOrFifoIsRefused) {
  EXPECT_CONTAINS(ErrorOf([] { (void)ReadBinaryFile("/dev/zero"); }), "/dev/zero: is not a regular file");
  const std::string fifo = P("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Without a writer an ordinary open would block forever.
  EXPECT_CONTAINS(ErrorOf([&] { (void)ReadTextFile(fifo); }), "is not a regular file");
}

TEST_F(AtomicFileTest, ReadsWholeFilesAndNamesMissingOnes) {
  std::string bytes(200000, 'x');
  bytes[7] = '\0';
  bytes[199999] = '\n';
  std::ofstream(P("f"), std::ios::binary) << bytes;
  EXPECT_EQ(ReadTextFile(P("f")), bytes);
  EXPECT_EQ(ReadBinaryFile(P("f")).size(), bytes.size());
  EXPECT_CONTAINS(ErrorOf([&] { (void)ReadTextFile(P("missing")); }),
                  "missing: cannot open: No such file or directory");
}

TEST_F(AtomicFileTest, WritesAndReplacesWhole) {
  WriteFileAtomically(P("out"), std::string("first"));
  WriteFileAtomically(P("out"), std::string("second"));
  EXPECT_EQ(Slurp(P("out")), "second");
  EXPECT_EQ(Leftovers(), "");
}

TEST_F(AtomicFileTest, OutputThatIsADirectoryIsRefused) {
  fs::create_directory(P("sub"));
  EXPECT_CONTAINS(ErrorOf([&] { WriteFileAtomically(P("sub"), std::string("x")); }),
                  "sub: is a directory; expected the name of the file to write");
  EXPECT_EQ(Leftovers(), "");
}

TEST_F(AtomicFileTest, SymbolicLinksAreWrittenThrough) {
  // The link stays a link; its target gets the content (as cp does).
  std::ofstream(P("target")) << "old";
  fs::create_symlink("target", P("link"));
  WriteFileAtomically(P("link"), std::string("new"));
  EXPECT_TRUE(fs::is_symlink(P("link")));
  EXPECT_EQ(Slurp(P("target")), "new");
  // A chain of links, and a dangling one, whose target is created.
  fs::create_symlink("link", P("link2"));
  WriteFileAtomically(P("link2"), std::string("newer"));
  EXPECT_TRUE(fs::is_symlink(P("link2")));
  EXPECT_EQ(Slurp(P("target")), "newer");
  fs::create_symlink("created", P("dangling"));
  WriteFileAtomically(P("dangling"), std::string("made"));
  EXPECT_TRUE(fs::is_symlink(P("dangling")));
  EXPECT_EQ(Slurp(P("created")), "made");
  EXPECT_EQ(ResolveOutputPath(P("link2")), P("target"));
  EXPECT_EQ(Leftovers(), "");
  // A loop is an error, not a hang.
  fs::create_symlink("loop_b", P("loop_a"));
  fs::create_symlink("loop_a", P("loop_b"));
  EXPECT_CONTAINS(ErrorOf([&] { WriteFileAtomically(P("loop_a"), std::string("x")); }),
                  "too many levels of symbolic links");
}

TEST_F(AtomicFileTest, FileSizeLimitFailsCleanly) {
  // SIGXFSZ would kill the program and leave OUT.tmp.<pid>; the writer
  // ignores it, reports EFBIG and removes the temporary file. In a child, so
  // the limit stays there.
  const std::string out = P("big");
  EXPECT_EXIT(
      {
        struct rlimit limit {};
        limit.rlim_cur = limit.rlim_max = 4096;
        ::setrlimit(RLIMIT_FSIZE, &limit);
        const std::string data(100000, 'x');
        try {
          WriteFileAtomically(out, data);
        } catch (const ToolError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(3);
        }
        std::exit(0);
      },
      ::testing::ExitedWithCode(3), "big: write failed: file too large");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(Leftovers(), "");
}

void RaiseSigterm() { std::raise(SIGTERM); }

TEST_F(AtomicFileTest, TerminationMidWriteRemovesTheTemporaryFile) {
  const std::string out = P("killed");
  EXPECT_EXIT(
      {
        detail::SetBeforeRenameHookForTest(RaiseSigterm);
        WriteFileAtomically(out, std::string(1000, 'x'));
        std::exit(0);
      },
      ::testing::KilledBySignal(SIGTERM), "");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(Leftovers(), "");
  // The handlers are the program's own again once a write is done.
  WriteFileAtomically(out, std::string("after"));
  struct sigaction now {};
  ::sigaction(SIGTERM, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
  ::sigaction(SIGXFSZ, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
}

}  // namespace
}  // namespace tools
