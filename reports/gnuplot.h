#pragma once

#include <string>

namespace dasr {

/// Runs gnuplot (Debian gnuplot-nox) on `script`, fed through a pipe to its standard input: no user
/// text ever reaches a shell. Data are read from files the script names; quote every path and label
/// with GnuplotQuote. Throws std::runtime_error with gnuplot's messages if it is missing or fails.
void RunGnuplot(const std::string& script);

/// `text` as a gnuplot single-quoted string literal ('it''s'); newlines become spaces.
std::string GnuplotQuote(const std::string& text);

}  // namespace dasr
