// The one atomic file write (dlc_cli/atomic_file.hpp): the bytes arrive whole, an existing file
// is replaced, and a failed write (missing directory, a write cut short, a rename refused) throws a
// message naming the path, leaves no temp file and keeps the old file as it was.
#include "dlc_cli/atomic_file.hpp"

#include <sys/resource.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace {

using Catch::Matchers::Contains;

// Files may grow to at most limit bytes while it lives (a write past it fails with EFBIG instead of
// raising SIGXFSZ): a write cut short without a full disk, also when the tests run as root.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t limit) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    saved_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lowered = saved_;
    lowered.rlim_cur = limit;
    ::setrlimit(RLIMIT_FSIZE, &lowered);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, saved_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*saved_handler_)(int) = SIG_DFL;
};

}  // namespace

TEST_CASE("atomic write: the bytes arrive and replace an existing file", "[files]") {
  dlc_test::TempDir dir("atomic_write");
  const std::string path = dir.file("result.bin");
  const std::string bytes("binary\0bytes\n\xff", 14);
  dlc::cli::write_file_atomically(path, bytes);
  CHECK(dlc_test::read_text(path) == bytes);
  dlc::cli::write_file_atomically(path, "shorter\n");
  CHECK(dlc_test::read_text(path) == "shorter\n");
  dlc::cli::write_file_atomically(path, "");
  CHECK(std::filesystem::file_size(path) == 0);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  // A temp file a killed write left behind is replaced, not appended to.
  dlc_test::write_text(path + ".tmp", "left by a kill, longer than the new content");
  dlc::cli::write_file_atomically(path, "new\n");
  CHECK(dlc_test::read_text(path) == "new\n");
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST_CASE("atomic write: into a missing directory fails, naming the path", "[files]") {
  dlc_test::TempDir dir("atomic_missing");
  const std::string path = dir.file("none/x.txt");
  CHECK_THROWS_WITH(dlc::cli::write_file_atomically(path, "x"),
                    Contains("cannot write " + path) && Contains("No such file or directory"));
  CHECK_FALSE(std::filesystem::exists(dir.file("none")));
  CHECK(std::filesystem::is_empty(dir.path()));  // no temp file anywhere
}

TEST_CASE("atomic write: the old file survives a failed write and no temp file is left",
          "[files]") {
  dlc_test::TempDir dir("atomic_failed");
  const std::string path = dir.file("result.txt");
  dlc_test::write_text(path, "earlier results\n");

  SECTION("the write is cut short") {
    const FileSizeLimit limit(4096);
    CHECK_THROWS_WITH(dlc::cli::write_file_atomically(path, std::string(64 * 1024, 'x')),
                      Contains("cannot write " + path + " (write)"));
  }
  SECTION("the rename is refused (the target is a directory)") {
    const std::string blocked = dir.file("blocked");
    std::filesystem::create_directories(blocked + "/inside");
    CHECK_THROWS_WITH(dlc::cli::write_file_atomically(blocked, "x"),
                      Contains("cannot write " + blocked + " (rename)"));
    CHECK(std::filesystem::is_directory(blocked + "/inside"));
    CHECK_FALSE(std::filesystem::exists(blocked + ".tmp"));
  }
  CHECK(dlc_test::read_text(path) == "earlier results\n");
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
}
