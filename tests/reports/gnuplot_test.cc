// RunGnuplot: the figures a script asks for, a script far larger than a pipe's buffer, and the
// messages of a gnuplot that fails or is missing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "reports/gnuplot.h"

namespace dasr {
namespace {

namespace fs = std::filesystem;

// A fresh folder for one test's figures.
fs::path Folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dasr_gnuplot_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RunGnuplot, DrawsEveryFigureOfAScriptLargerThanAPipeBuffer) {
  const fs::path dir = Folder("large");
  constexpr int kPoints = 200000;  // about 2 MB of datablock: many pipe buffers (64 KiB), many file blocks
  std::string script = "set terminal svg size 400,300\n$points << EOD\n";
  for (int i = 0; i < kPoints; ++i) script += std::to_string(i) + " " + std::to_string((i * 7919) % 1000) + "\n";
  script += "EOD\n";
  for (const char* name : {"first.svg", "second.svg"}) {
    script += "set output " + GnuplotQuote((dir / name).string()) + "\nplot $points using 1:2 with dots title 'it''s'\nunset output\n";
  }
  ASSERT_GT(script.size(), 1000000u);
  RunGnuplot(script);
  for (const char* name : {"first.svg", "second.svg"}) {
    const std::string svg = Slurp(dir / name);
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << name << ": the whole datablock was read and drawn";
  }
  fs::remove_all(dir);
}

TEST(RunGnuplot, AFailingScriptThrowsWithGnuplotsMessage) {
  try {
    RunGnuplot("set terminal svg\nthis_is_no_gnuplot_command 1 2 3\n");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gnuplot failed (exit"), std::string::npos) << what;
    EXPECT_NE(what.find("this_is_no_gnuplot_command"), std::string::npos) << "gnuplot's own message: " << what;
  }
}

TEST(RunGnuplot, AMissingGnuplotSaysHowToInstallIt) {
  const char* path = std::getenv("PATH");
  const std::string saved = path == nullptr ? "" : path;
  const fs::path empty = Folder("no_gnuplot");
  setenv("PATH", empty.c_str(), 1);
  std::string what;
  try {
    RunGnuplot("set terminal svg\n");
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  setenv("PATH", saved.c_str(), 1);
  fs::remove_all(empty);
  EXPECT_NE(what.find("apt-get install gnuplot-nox"), std::string::npos) << "got: " << what;
}

}  // namespace
}  // namespace dasr
