#pragma once

#include <string>

namespace dasr {

/// `text` safe as HTML or XML element content or a quoted attribute value: & < > " ' escaped
/// (' as &#39;, which both read). The reports, the JUnit file and the URDF export use it.
std::string HtmlEscape(const std::string& text);

}  // namespace dasr
