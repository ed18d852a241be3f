#pragma once

// What the plugin scan needs to know about a file before loading it, read from its ELF tables
// with every offset checked against the file (a damaged file must not crash the scan).

#include <filesystem>
#include <string>

namespace gridfuse::detail {

enum class ElfVerdict { kNotElf, kCorrupt, kOk };

struct ElfCheck {
  ElfVerdict verdict = ElfVerdict::kNotElf;
  std::string why;          ///< for kCorrupt: what is out of bounds
  bool has_symbol = false;  ///< for kOk: the symbol was found in the section
};

/// Reads the ELF header, section headers and symbol tables of `file` and says whether a global
/// symbol `symbol` is defined in section `section`. A 64-bit little-endian ELF is expected; any
/// table, section or string that would lie outside the file makes the file kCorrupt.
[[nodiscard]] ElfCheck checkElf(const std::filesystem::path& file, const std::string& symbol,
                                const std::string& section);

}  // namespace gridfuse::detail
