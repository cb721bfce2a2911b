// The bad-input corpus (tests/data/bad/, listed in its manifest.yaml) through the real CLI: every
// malformed dataset, config and rig gives a clear error naming the file and, where it applies,
// the line or key; exits non-zero; and never crashes (no signal, no "unexpected error", no
// sanitizer report).
//
// A dataset entry is an overlay on a copy of tests/data/fixture: its files replace the
// fixture's, and the paths listed in its DELETE file are removed. A config entry is used as is.
#include <sys/wait.h>

#include <cstdlib>
#include <set>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "data/test_dataset.hpp"
#include "trifuse/core/build_info.hpp"

namespace trifuse::data {
namespace {

using namespace trifuse::data::testing;

const std::string kBad = std::string(TRIFUSE_SOURCE_DIR) + "/tests/data/bad";
const std::string kFixture = std::string(TRIFUSE_SOURCE_DIR) + "/tests/data/fixture";

struct Entry {
  std::string input;                 ///< relative to tests/data/bad
  std::vector<std::string> args;     ///< {input} stands for the input's path
  std::vector<std::string> expect;   ///< substrings of the command's output
  int line = 0;                      ///< of the entry in manifest.yaml
  std::string needs;                 ///< `needs: learned` or `geometry`: the layer the command needs
};

// False when the entry needs a layer this build leaves out.
bool layer_built(const Entry& e) {
  if (e.needs == "learned") return build_info::kWithTorch;
  if (e.needs == "geometry") return build_info::kWithGeometry;
  return true;
}

std::vector<Entry> manifest() {
  const YAML::Node root = YAML::LoadFile(kBad + "/manifest.yaml");
  std::vector<Entry> out;
  for (const auto& n : root) {
    Entry e;
    e.input = n["input"].as<std::string>();
    e.args = n["args"].as<std::vector<std::string>>();
    e.expect = n["expect"].as<std::vector<std::string>>();
    e.line = n.Mark().line + 1;
    if (n["needs"]) e.needs = n["needs"].as<std::string>();
    out.push_back(e);
  }
  return out;
}

// Makes the dataset of an overlay entry in `dir`.
void build_dataset(const std::string& overlay, const std::string& dir) {
  fs::copy(kFixture, dir, fs::copy_options::recursive);
  for (const auto& f : fs::recursive_directory_iterator(overlay)) {
    const fs::path rel = fs::relative(f.path(), overlay);
    if (!f.is_regular_file() || rel == "DELETE") continue;
    fs::create_directories((fs::path(dir) / rel).parent_path());
    fs::copy_file(f.path(), fs::path(dir) / rel, fs::copy_options::overwrite_existing);
  }
  if (fs::exists(overlay + "/DELETE"))
    for (const auto& rel : read_lines(overlay + "/DELETE"))
      if (!rel.empty()) fs::remove(fs::path(dir) / rel);
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

TEST(BadInputs, TheManifestListsAtLeastThirtyInputsAndEveryFileOfTheCorpus) {
  const auto entries = manifest();
  EXPECT_GE(entries.size(), 30u);
  std::set<std::string> listed;
  for (const auto& e : entries) {
    listed.insert(e.input);
    EXPECT_TRUE(fs::exists(kBad + "/" + e.input)) << e.input;
    EXPECT_FALSE(e.expect.empty()) << e.input << ": say what the error must name";
  }
  for (const char* sub : {"datasets", "configs", "checkpoints"})
    for (const auto& f : fs::directory_iterator(kBad + "/" + sub)) {
      const std::string rel = std::string(sub) + "/" + f.path().filename().string();
      if (rel.find("_ok_") == std::string::npos) EXPECT_TRUE(listed.count(rel)) << rel << " is not in manifest.yaml";
    }
}

TEST(BadInputs, TheFixtureItselfIsSound) {
  ASSERT_TRUE(fs::exists(TRIFUSE_CLI_PATH)) << TRIFUSE_CLI_PATH;
  TempDir tmp;
  const int status = std::system((quote(TRIFUSE_CLI_PATH) + " dataset check " + quote(kFixture) + " > " +
                                  quote(tmp.sub("out.txt")) + " 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(tmp.sub("out.txt"));
}

TEST(BadInputs, EveryInputGivesAClearErrorAndExitsNonZeroWithoutACrash) {
  ASSERT_TRUE(fs::exists(TRIFUSE_CLI_PATH)) << TRIFUSE_CLI_PATH;
  for (const auto& e : manifest()) {
    if (!layer_built(e)) continue;
    SCOPED_TRACE("manifest.yaml:" + std::to_string(e.line) + ": " + e.input);
    TempDir tmp;
    std::string input = kBad + "/" + e.input;
    if (fs::is_directory(input)) {
      build_dataset(input, tmp.sub("ds"));
      input = tmp.sub("ds");
    }
    std::string cmd = quote(TRIFUSE_CLI_PATH);
    for (std::string a : e.args) {
      for (const auto& [from, to] : {std::pair<std::string, std::string>{"{input}", input}, {"{tmp}", tmp.str()}}) {
        const auto at = a.find(from);
        if (at != std::string::npos) a.replace(at, from.size(), to);
      }
      cmd += " " + quote(a);
    }
    const std::string out = tmp.sub("out.txt");
    const int status = std::system((cmd + " > " + quote(out) + " 2>&1").c_str());
    const std::string text = read_text(out);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << cmd << "\n" << text;
    EXPECT_NE(WEXITSTATUS(status), 0) << cmd << "\n" << text;
    EXPECT_EQ(text.find("unexpected error"), std::string::npos) << text;
    EXPECT_EQ(text.find("Sanitizer"), std::string::npos) << text;
    for (const auto& s : e.expect) EXPECT_NE(text.find(s), std::string::npos) << "expected '" << s << "' in:\n" << text;
  }
}

}  // namespace
}  // namespace trifuse::data
