#pragma once

#include <string>

#include "common/markup_escape.h"  // HtmlEscape, shared with the engine

namespace dasr {

/// `text` as one POSIX shell word: unchanged if it is made only of safe characters, else in single
/// quotes (a quote inside written '\''), so a printed command can be pasted as it is.
std::string ShellQuote(const std::string& text);

/// `text` safe inside a Markdown table cell or line: | ` * _ [ ] < > \ escaped, newlines as spaces.
std::string MarkdownEscape(const std::string& text);

/// RFC 4648 base64 of `bytes` (for data: URIs).
std::string Base64(const std::string& bytes);

}  // namespace dasr
