// libFuzzer harness: the sbatch script writer (slurm_script) on arbitrary paths, names and [slurm]
// values. The input is NUL-separated fields: grid file, grid name, output root, executable,
// partition, time, mem, account, one task option. A value it cannot write must be refused with
// InputError; a script it writes must read back, with both readers of tests/app/sbatch_reader.hpp,
// as exactly the intended directives and command line, and must have no line the benign script
// does not have (a value that ended a line would run as a command): else __builtin_trap().
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "app/sbatch_reader.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = text.find('\n', at);
    lines.push_back(text.substr(at, end - at));
    at = end == std::string::npos ? text.size() : end + 1;
  }
  return lines;
}

std::string script_of(const std::vector<std::string>& f) {
  oobleck::Grid grid;
  grid.file = f[0];
  grid.name = f[1];
  oobleck::SlurmSettings s;
  s.partition = f[4];
  s.time = f[5];
  s.memory = f[6];
  s.account = f[7];
  return oobleck::slurm_script(grid, s, f[2], {0, 1}, f[3], {f[8]});
}

// The directives and the task's words the script must hold for these fields.
std::vector<std::string> expected_directives(const std::vector<std::string>& f, const std::string& root) {
  std::string pattern;
  for (const char c : root) pattern += c == '%' ? std::string("%%") : std::string(1, c);
  std::vector<std::string> d = {"--job-name=oobleck-" + f[1], "--array=0-1", "--output=" + pattern + "/slurm/%A_%a.out",
                                "--open-mode=append", "--cpus-per-task=1"};
  if (!f[5].empty()) d.push_back("--time=" + f[5]);
  if (!f[6].empty()) d.push_back("--mem=" + f[6]);
  if (!f[4].empty()) d.push_back("--partition=" + f[4]);
  if (!f[7].empty()) d.push_back("--account=" + f[7]);
  d.insert(d.end(), {"--signal=B:TERM@300", "--requeue"});
  return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> f;
  for (std::size_t at = 0; f.size() < 8;) {
    const std::size_t end = input.find('\0', at);
    f.push_back(at < input.size() ? input.substr(at, end - at) : "");
    at = end == std::string::npos ? input.size() : end + 1;
    if (f.size() == 8) f.push_back(at < input.size() ? input.substr(at) : "");
  }
  std::string script;
  try {
    script = script_of(f);
  } catch (const oobleck::InputError&) {
    return 0;
  }
  const std::string root = std::filesystem::absolute(f[2]).lexically_normal().string();
  const auto directives = oobleck::testing::sbatch_directives(script);
  if (!directives || *directives != expected_directives(f, root)) __builtin_trap();
  // Line by line against the same script of benign values: comments stay comments, the fixed lines
  // stay as they are, and the one command line holds exactly the intended words.
  std::vector<std::string> benign = {"grid.toml", "name", "/out", "/bin/oobleck", "p", "1", "1", "a", "--x"};
  for (const std::size_t k : {4u, 5u, 6u, 7u})
    if (f[k].empty()) benign[k].clear();
  const auto reference = lines_of(script_of(benign)), written = lines_of(script);
  if (reference.size() != written.size()) __builtin_trap();
  for (std::size_t k = 0; k < written.size(); ++k) {
    if (reference[k].rfind("/bin/oobleck sweep ", 0) == 0) {
      const std::string line = written[k];
      if (line.size() < 2 || line.substr(line.size() - 2) != " &") __builtin_trap();
      const auto words = oobleck::testing::command_words(line.substr(0, line.size() - 2));
      const std::vector<std::string> intended = {f[3], "sweep", f[0], "--out", root, "--task", "$SLURM_ARRAY_TASK_ID",
                                                 f[8]};
      if (!words || *words != intended) __builtin_trap();
    } else if (reference[k].rfind('#', 0) == 0 ? written[k].rfind('#', 0) != 0 : written[k] != reference[k]) {
      __builtin_trap();
    }
  }
  return 0;
}
