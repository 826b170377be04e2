// Output folders: which strings may be folder names (and that the case file applies it), the
// exclusive lock, stale temporaries, and the all-or-nothing write under a file-size limit.
#include "oobleck/io/output_directory.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "oobleck/io/case_file.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using oobleck::unsafe_folder_name;

namespace {

const char* kMinimal = "[system]\nn = 8\nphi = 0.3\n[flow]\nshear_rate = 1\n";

// A pid no process has: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

}  // namespace

TEST(FolderName, plain_names_pass_and_paths_dots_and_controls_do_not) {
  for (const char* good : {"quickstart", "rate1e+06_phi0.56", "phi_0.56_\xce\xb3", "2024", "_x", "a..b"})
    EXPECT_FALSE(unsafe_folder_name("name", good).has_value()) << good;
  for (const char* bad : {"", ".", "..", "../x", "a/b", "/abs", ".hidden", "-rf", "+1", "a b", "a\\b", "a\nb", "a\tb",
                          "a\xc2\x85"})  // U+0085 (NEL) is a control character
    EXPECT_TRUE(unsafe_folder_name("name", bad).has_value()) << bad;
  EXPECT_FALSE(unsafe_folder_name("name", std::string(255, 'a')).has_value());
  EXPECT_TRUE(unsafe_folder_name("name", std::string(256, 'a')).has_value());
  EXPECT_EQ(*unsafe_folder_name("[labels] flow.shear_rate", "../x"),
            "[labels] flow.shear_rate = \"../x\" is not a safe folder name (accepted: " +
                std::string(oobleck::kFolderNameRule) + ")");
  EXPECT_EQ(*unsafe_folder_name("name", "a\nb"),
            "name = \"a\\u000Ab\" is not a safe folder name (accepted: " + std::string(oobleck::kFolderNameRule) + ")");
}

TEST(FolderName, a_case_name_that_is_a_path_is_an_input_error_at_its_line) {
  const std::string rule = std::string(oobleck::kFolderNameRule);
  try {
    oobleck::parse_case(std::string("name = \"../x\"\n") + kMinimal, "case.toml");
    FAIL() << "accepted name = \"../x\"";
  } catch (const oobleck::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "case.toml:1: name = \"../x\" is not a safe folder name (accepted: " + rule + ")");
  }
  try {
    oobleck::parse_case(kMinimal, "case.toml", {"name=../../etc"});
    FAIL() << "accepted --set name=../../etc";
  } catch (const oobleck::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set name=../../etc: name = \"../../etc\" is not a safe folder name (accepted: " + rule + ")");
  }
  // The default, the file's stem, is held to the same rule (it names out/<name> too).
  EXPECT_THROW(oobleck::parse_case(kMinimal, "/cases/...toml"), oobleck::InputError);
  EXPECT_EQ(oobleck::parse_case(kMinimal, "/cases/quick.toml").name, "quick");
}

TEST(ExclusiveLock, a_second_holder_is_refused_naming_the_first_holders_pid_until_it_lets_go) {
  const fs::path dir = oobleck::testing::temp_dir("exclusive_lock");
  const fs::path file = oobleck::run_lock_file(dir / "run.h5");
  EXPECT_EQ(file, dir / ".run.h5.lock");
  {
    const oobleck::ExclusiveLock first(file, "run.h5");
    EXPECT_EQ(oobleck::lock_holder(file), getpid());
    try {
      // Another open file description: refused as another process would be.
      const oobleck::ExclusiveLock second(file, "run.h5");
      FAIL() << "took a held lock";
    } catch (const oobleck::InputError& e) {
      EXPECT_NE(
          std::string(e.what()).find("run.h5 is in use by another oobleck process (pid " + std::to_string(getpid())),
          std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(oobleck::ExclusiveLock again(file, "run.h5"));
  EXPECT_TRUE(fs::exists(file));  // kept: removing it would let two processes lock two files
}

TEST(StaleTemporaries, only_the_files_temporaries_are_removed) {
  const fs::path dir = oobleck::testing::temp_dir("stale_temporaries");
  const std::string stale = "run.h5.tmp" + std::to_string(dead_pid());
  for (const std::string& name :
       {stale, std::string("run.h5.tmpx1"), std::string("other.h5.tmp12"), std::string("run.h5")})
    std::ofstream(dir / name) << "x";
  const std::vector<fs::path> removed = oobleck::remove_stale_temporaries(dir / "run.h5");
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0].filename(), stale);
  EXPECT_FALSE(fs::exists(dir / stale));
  for (const char* kept : {"run.h5.tmpx1", "other.h5.tmp12", "run.h5"}) EXPECT_TRUE(fs::exists(dir / kept)) << kept;
}

// RLIMIT_FSIZE makes a write past the limit fail with EFBIG (SIGXFSZ ignored): the path a full
// disk (ENOSPC) takes, without needing root for a small file system.
TEST(AtomicWrite, a_write_past_the_size_limit_fails_leaving_the_old_file_and_no_temporary) {
  const fs::path dir = oobleck::testing::temp_dir("atomic_write");
  const fs::path file = dir / "table.csv";
  std::ofstream(file) << "old";
  const pid_t child = fork();
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1000, 1000};
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      oobleck::write_file_atomically(file, std::string(5000, 'n'));
    } catch (const std::system_error& e) {
      const std::string what = e.what();
      _exit(e.code().value() == EFBIG && what.find("5000 bytes needed") != std::string::npos &&
                    what.find("file size limit (ulimit -f) 1000 bytes") != std::string::npos
                ? 0
                : 2);
    }
    _exit(1);  // no error
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the write did not fail; 2: the error does not say why";
  EXPECT_EQ(oobleck::testing::read_text(file), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no table.csv.tmp<pid>
  oobleck::write_file_atomically(file, "new");
  EXPECT_EQ(oobleck::testing::read_text(file), "new");
}
