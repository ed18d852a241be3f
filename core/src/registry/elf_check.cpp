#include "elf_check.hpp"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <system_error>
#include <vector>

namespace gridfuse::detail {

namespace {

// Does [offset, offset + size) lie within a file of `file_size` bytes (without overflow)?
bool inside(std::uint64_t offset, std::uint64_t size, std::uint64_t file_size) {
  return offset <= file_size && size <= file_size - offset;
}

ElfCheck corrupt(std::string why) { return {ElfVerdict::kCorrupt, std::move(why), false}; }

class Reader {
 public:
  explicit Reader(const std::filesystem::path& file) : in_(file, std::ios::binary) {
    std::error_code ec;
    size_ = std::filesystem::file_size(file, ec);
    ok_ = in_ && !ec;
  }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  // Reads `n` bytes at `offset`; false when they are not all inside the file.
  bool read(std::uint64_t offset, void* out, std::uint64_t n) {
    if (!inside(offset, n, size_)) return false;
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    return static_cast<bool>(in_);
  }
  // A whole string table, or empty when it is not inside the file or not NUL-terminated.
  std::vector<char> strings(const Elf64_Shdr& s) {
    std::vector<char> t;
    if (s.sh_type != SHT_STRTAB || s.sh_size == 0 || !inside(s.sh_offset, s.sh_size, size_)) {
      return t;
    }
    t.resize(s.sh_size);
    if (!read(s.sh_offset, t.data(), s.sh_size) || t.back() != '\0') t.clear();
    return t;
  }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
  bool ok_ = false;
};

}  // namespace

ElfCheck checkElf(const std::filesystem::path& file, const std::string& symbol,
                  const std::string& section) {
  Reader r(file);
  char ident[EI_NIDENT];
  if (!r.ok() || !r.read(0, ident, EI_NIDENT) || std::memcmp(ident, ELFMAG, SELFMAG) != 0) {
    return {};
  }
  Elf64_Ehdr eh;
  if (!r.read(0, &eh, sizeof eh)) return corrupt("shorter than an ELF header");
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB) {
    return corrupt("not a 64-bit little-endian ELF file");
  }
  if (eh.e_shnum == 0 || eh.e_shentsize != sizeof(Elf64_Shdr)) {
    return corrupt("no section headers of the expected size");
  }
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  if (!r.read(eh.e_shoff, sections.data(), eh.e_shnum * sizeof(Elf64_Shdr))) {
    return corrupt("section header table beyond the end of the file");
  }
  if (eh.e_shstrndx >= eh.e_shnum) return corrupt("section name table index out of range");
  const std::vector<char> names = r.strings(sections[eh.e_shstrndx]);
  if (names.empty()) return corrupt("section name table out of bounds or unterminated");
  std::size_t wanted = 0;  // index of `section`; 0 (SHN_UNDEF) when there is none
  for (std::size_t i = 0; i < sections.size(); ++i) {
    if (sections[i].sh_name >= names.size()) return corrupt("section name outside its table");
    if (section == &names[sections[i].sh_name]) wanted = i;
  }
  ElfCheck out{ElfVerdict::kOk, {}, false};
  for (const Elf64_Shdr& s : sections) {
    if (s.sh_type != SHT_SYMTAB && s.sh_type != SHT_DYNSYM) continue;
    if (s.sh_entsize != sizeof(Elf64_Sym) || s.sh_link >= sections.size()) {
      return corrupt("symbol table with a bad entry size or string table link");
    }
    std::vector<Elf64_Sym> symbols(s.sh_size / sizeof(Elf64_Sym));
    if (!r.read(s.sh_offset, symbols.data(), symbols.size() * sizeof(Elf64_Sym))) {
      return corrupt("symbol table beyond the end of the file");
    }
    const std::vector<char> text = r.strings(sections[s.sh_link]);
    if (text.empty() && !symbols.empty()) {
      return corrupt("symbol string table out of bounds or unterminated");
    }
    for (const Elf64_Sym& sym : symbols) {
      if (sym.st_name >= text.size()) return corrupt("symbol name outside its string table");
      const bool global = ELF64_ST_BIND(sym.st_info) != STB_LOCAL;
      if (wanted != 0 && global && sym.st_shndx == wanted && symbol == &text[sym.st_name]) {
        out.has_symbol = true;
      }
    }
  }
  return out;
}

}  // namespace gridfuse::detail
