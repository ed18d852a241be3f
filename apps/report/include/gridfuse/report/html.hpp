#pragma once

#include <map>
#include <string>

namespace gridfuse::report {

/// Standard base64 (RFC 4648, with padding).
[[nodiscard]] std::string base64(const std::string& bytes);

/// A self-contained HTML page from the Markdown subset the reports use: `#`/`##`/`###` headings,
/// pipe tables (the `|---|` rule line is dropped), paragraphs, `**bold**`, `` `code` `` and
/// images `![alt](src)`. An image whose `src` is a key of `svgs` is inlined as that SVG; one in
/// `pngs` becomes a base64 data URI; others are dropped.
[[nodiscard]] std::string markdownToHtml(const std::string& markdown, const std::string& title,
                                         const std::map<std::string, std::string>& svgs,
                                         const std::map<std::string, std::string>& pngs);

}  // namespace gridfuse::report
