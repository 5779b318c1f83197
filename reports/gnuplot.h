#pragma once

#include <string>

namespace dasr {

/// Runs gnuplot (Debian gnuplot-nox) on `script`, written to a temporary file that gnuplot is started
/// on without a shell: no user text ever reaches one. Data are read from files the script names or
/// from its own datablocks; quote every path and label with GnuplotQuote. Throws std::runtime_error
/// with gnuplot's messages if it is missing or fails.
void RunGnuplot(const std::string& script);

/// `text` as a gnuplot single-quoted string literal ('it''s'); newlines become spaces.
std::string GnuplotQuote(const std::string& text);

}  // namespace dasr
