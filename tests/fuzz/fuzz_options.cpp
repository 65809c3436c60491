// fuzz_options: the bytes, split at NUL bytes, as the words of a posicast command line, parsed by
// the tool's own option set (cli/app.hpp: add_commands in dry mode, so that nothing runs or
// touches a file; every option's conversion and check still runs).
//
// Checks: app.parse either succeeds or throws CLI::ParseError (help requests included) or
// posicast::Error; any other exception, or a crash, is a failure. On a help request the help text
// is formatted too (as the tool prints it).
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app.hpp"
#include "fuzz_support.hpp"
#include "posicast/rt/status.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;  // a command line; longer inputs only slow the search down
  std::vector<std::string> words{"posicast"};
  std::string word;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      words.push_back(word);
      word.clear();
    } else {
      word.push_back(static_cast<char>(data[i]));
    }
  }
  if (size > 0) words.push_back(word);  // the last word (empty if the input ends with NUL)
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());

  static CLI::App& app = []() -> CLI::App& {
    static CLI::App a{"posicast", "posicast"};
    a.require_subcommand(1);
    posicast::cli::add_commands(a, posicast::cli::Execution::dry());
    return a;
  }();
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::CallForHelp&) { (void)app.help(); } catch (const CLI::CallForAllHelp&) {
    (void)app.help("", CLI::AppFormatMode::All);
  } catch (const CLI::ParseError&) {
  } catch (const posicast::Error&) {
  } catch (const std::exception& e) {
    FUZZ_CHECK(false, "parse threw an exception that is neither CLI::ParseError nor posicast::Error: %s", e.what());
  }
  return 0;
}
