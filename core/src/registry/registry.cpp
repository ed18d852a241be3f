#include "gridfuse/registry/registry.hpp"

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>

#include "elf_check.hpp"
#include "gridfuse/config/config_node.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/plugin/api.hpp"

namespace gridfuse {

namespace fs = std::filesystem;
namespace dll = boost::dll;

std::vector<fs::path> defaultPluginDirs() {
  std::vector<fs::path> dirs;
  // Installed layout: <prefix>/bin/gridfuse, <prefix>/<libdir>/libgridfuse_core.so and
  // <prefix>/<libdir>/gridfuse/plugins. The library's own location also serves programs that are
  // not installed with it (the Python module inside an interpreter).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  dll::fs::error_code bec;
  // Loaded through a relative run path, the library's name reads ".../gridfuse/../../../lib...".
  const fs::path core = fs::path(boost::dll::this_line_location(bec).string()).lexically_normal();
  for (const fs::path& installed :
       {ec ? fs::path() : exe.parent_path().parent_path() / GRIDFUSE_INSTALLED_PLUGIN_DIR,
        bec ? fs::path() : core.parent_path() / "gridfuse" / "plugins"}) {
    if (!installed.empty() && fs::is_directory(installed, ec)) {
      dirs.push_back(installed);
      return dirs;
    }
  }
#ifdef GRIDFUSE_BUILD_PLUGIN_DIR
  dirs.emplace_back(GRIDFUSE_BUILD_PLUGIN_DIR);
#endif
  return dirs;
}

std::vector<fs::path> SearchPath::resolve() const {
  std::vector<fs::path> out = cli;
  if (use_environment) {
    if (const char* env = std::getenv("GRIDFUSE_PLUGIN_PATH")) {
      std::stringstream ss(env);
      std::string item;
      while (std::getline(ss, item, ':')) {
        if (!item.empty()) out.emplace_back(item);
      }
    }
  }
  out.insert(out.end(), session.begin(), session.end());
  if (use_default) {
    for (auto& d : defaultPluginDirs()) out.push_back(std::move(d));
  }
  return out;
}

namespace {

bool looksLikeLibrary(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.size() > 3 && (name.ends_with(".so") || name.find(".so.") != std::string::npos);
}

// `<name>` of a file named `libgridfuse_<name>.so`, else empty.
std::string presumedName(const fs::path& p) {
  const std::string f = p.filename().string();
  constexpr std::string_view kPrefix = "libgridfuse_", kSuffix = ".so";
  if (f.size() <= kPrefix.size() + kSuffix.size() || !f.starts_with(kPrefix) ||
      !f.ends_with(kSuffix)) {
    return {};
  }
  return f.substr(kPrefix.size(), f.size() - kPrefix.size() - kSuffix.size());
}

// Whether `elf` says the file is ours; a damaged file is refused by name.
std::optional<bool> isPlugin(const detail::ElfCheck& elf, const fs::path& file,
                             std::optional<RejectedPlugin>& rejection) {
  if (elf.verdict == detail::ElfVerdict::kNotElf) return false;  // not a shared object at all
  if (elf.verdict == detail::ElfVerdict::kCorrupt) {
    rejection =
        RejectedPlugin{file, RejectReason::kNotLoadable, "is a damaged ELF file: " + elf.why};
    return std::nullopt;
  }
  return elf.has_symbol;  // or another library
}

// Loads a file the ELF check found to be a plugin: the entry, or why it is refused.
PluginRegistry::Probe load(const fs::path& file);

}  // namespace

PluginRegistry::Probe PluginRegistry::probe(const fs::path& file) {
  // 1. Is it ours? Read the symbol tables without loading (no code of the file runs), every
  // offset checked against the file: a damaged file is refused by name, never read out of bounds.
  Probe result;
  const std::optional<bool> ours =
      isPlugin(detail::checkElf(file, kApiVersionSymbol, kSection), file, result.rejection);
  if (!ours || !*ours) return result;
  return load(file);
}

namespace {

PluginRegistry::Probe load(const fs::path& file) {
  PluginRegistry::Probe result;
  // 2. Load it, resolving every symbol now so a plugin with missing symbols fails here.
  auto lib = std::make_shared<dll::shared_library>();
  try {
    lib->load(file, dll::load_mode::rtld_now | dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    // Boost appends an unrelated errno text; keep only the loader's own message.
    std::string why = e.what();
    const std::string tag = "dlerror system message: ";
    if (const auto at = why.find(tag); at != std::string::npos) {
      why = why.substr(at + tag.size());
      if (const auto close = why.rfind(')'); close != std::string::npos) why.resize(close);
    }
    result.rejection = RejectedPlugin{file, RejectReason::kNotLoadable, "cannot be loaded: " + why};
    return result;
  }
  // 3. ABI handshake before anything else of the plugin is called.
  for (const char* sym : {kApiVersionSymbol, kFingerprintSymbol, kInfoSymbol, kCreateSymbol}) {
    if (!lib->has(sym)) {
      result.rejection = RejectedPlugin{file, RejectReason::kMissingExport,
                                        std::string("does not export '") + sym + "'"};
      return result;
    }
  }
  const int version = lib->get_alias<int()>(kApiVersionSymbol)();
  if (version != kPluginApiVersion) {
    result.rejection =
        RejectedPlugin{file, RejectReason::kApiVersion,
                       "was built for plugin API version " + std::to_string(version) +
                           ", this host uses version " + std::to_string(kPluginApiVersion)};
    return result;
  }
  const std::string fingerprint = lib->get_alias<const char*()>(kFingerprintSymbol)();
  if (fingerprint != kBuildFingerprint) {
    result.rejection =
        RejectedPlugin{file, RejectReason::kFingerprint,
                       "was built as '" + fingerprint + "', this host is '" +
                           std::string(kBuildFingerprint) + "' (rebuild the plugin)"};
    return result;
  }
  try {
    PluginEntry entry{lib->get_alias<PluginInfo()>(kInfoSymbol)(), file, lib};
    if (entry.info.name.empty()) {
      result.rejection =
          RejectedPlugin{file, RejectReason::kBadDescription, "describes itself without a name"};
      return result;
    }
    result.entry = std::move(entry);
  } catch (const std::exception& e) {
    result.rejection = RejectedPlugin{file, RejectReason::kBadDescription,
                                      std::string("failed to describe itself: ") + e.what()};
  }
  return result;
}

}  // namespace

PluginRegistry::PluginRegistry(std::vector<fs::path> search_path) : path_(std::move(search_path)) {
  std::vector<fs::path> seen;
  for (const fs::path& dir : path_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    const fs::path canon = fs::weakly_canonical(dir, ec);
    if (std::find(seen.begin(), seen.end(), canon) != seen.end()) continue;
    seen.push_back(canon);
    std::vector<fs::path> files;
    for (const auto& de : fs::directory_iterator(dir, ec)) {
      if (de.is_regular_file(ec) && looksLikeLibrary(de.path())) files.push_back(de.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      Slot slot{f, {}, false, std::nullopt, std::nullopt};
      const std::optional<bool> ours =
          isPlugin(detail::checkElf(f, kApiVersionSymbol, kSection), f, slot.rejection);
      if (ours && !*ours) continue;
      slot.probed = !ours;  // a damaged file is refused as it is
      slot.presumed = presumedName(f);
      slots_.push_back(std::move(slot));
    }
  }
  // Files of other names are loaded now: which plugin they hold is known only then.
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slots_[k].presumed.empty()) probeSlot(k);
  }
}

void PluginRegistry::probeSlot(std::size_t k) const {
  if (slots_[k].probed) return;
  slots_[k].probed = true;
  // Which file holds a plugin first decides which one shadows the other: every earlier file that
  // may hold the same name is loaded before this one is judged. Files of other names were loaded
  // when the registry was made, and a `libgridfuse_<other>.so` holds `<other>` or is refused.
  const auto probeEarlier = [&](const std::string& name) {
    for (std::size_t j = 0; j < k; ++j) {
      if (!slots_[j].probed && slots_[j].presumed == name) probeSlot(j);
    }
  };
  if (!slots_[k].presumed.empty()) probeEarlier(slots_[k].presumed);
  const fs::path& file = slots_[k].file;
  Probe p = load(file);
  if (p.rejection) {
    slots_[k].rejection = std::move(p.rejection);
    return;
  }
  const PluginInfo& info = p.entry->info;
  const std::string& presumed = slots_[k].presumed;
  if (!presumed.empty() && info.name != presumed) {
    slots_[k].rejection = RejectedPlugin{file, RejectReason::kBadDescription,
                                         "holds the plugin '" + info.name + "', but a file named " +
                                             file.filename().string() + " must hold the plugin '" +
                                             presumed + "' (rename the file or the plugin)"};
    return;
  }
  if (presumed.empty()) probeEarlier(info.name);
  for (std::size_t j = 0; j < k; ++j) {
    if (!slots_[j].entry) continue;
    const PluginEntry& e = loaded_[*slots_[j].entry];
    if (e.info.name == info.name && e.info.kind == info.kind) {
      slots_[k].rejection = RejectedPlugin{
          file, RejectReason::kShadowed,
          "is shadowed by " + e.file.string() + " (same plugin name earlier in the search path)"};
      return;
    }
  }
  loaded_.push_back(std::move(*p.entry));
  slots_[k].entry = loaded_.size() - 1;
}

void PluginRegistry::probeAll() const {
  for (std::size_t k = 0; k < slots_.size(); ++k) probeSlot(k);
  // Listed once for every state: references into the lists stay valid until a plugin is loaded.
  if (listed_ == by_path_.size() + 1) return;
  listed_ = by_path_.size() + 1;
  plugins_.clear();
  rejected_.clear();
  for (const Slot& s : slots_) {
    if (s.entry) plugins_.push_back(loaded_[*s.entry]);
    if (s.rejection) rejected_.push_back(*s.rejection);
  }
  for (const std::size_t i : by_path_) plugins_.push_back(loaded_[i]);
}

const std::vector<PluginEntry>& PluginRegistry::plugins() const {
  probeAll();
  return plugins_;
}

const std::vector<RejectedPlugin>& PluginRegistry::rejected() const {
  probeAll();
  return rejected_;
}

const PluginEntry& PluginRegistry::find(PluginKind kind, const std::string& name) {
  const bool is_path = name.find('/') != std::string::npos || name.ends_with(".so");
  if (is_path) {
    const fs::path file = fs::absolute(name);
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      std::error_code ec;
      if (!fs::equivalent(slots_[k].file, file, ec)) continue;
      probeSlot(k);
      if (slots_[k].entry && loaded_[*slots_[k].entry].info.kind == kind)
        return loaded_[*slots_[k].entry];
    }
    for (const std::size_t i : by_path_) {
      std::error_code ec;
      if (fs::equivalent(loaded_[i].file, file, ec) && loaded_[i].info.kind == kind)
        return loaded_[i];
    }
    if (!fs::exists(file)) throw PluginLoadError("plugin file " + name + " does not exist");
    Probe p = probe(file);
    if (p.rejection) {
      const std::string msg = "plugin file " + name + " " + p.rejection->detail;
      if (p.rejection->isAbiMismatch()) throw ApiVersionMismatch(msg);
      throw PluginLoadError(msg);
    }
    if (!p.entry) {
      throw PluginLoadError("plugin file " + name + " is not a GridFuse plugin (it exports no '" +
                            std::string(kApiVersionSymbol) + "' in section '" + kSection + "')");
    }
    if (p.entry->info.kind != kind) {
      throw PluginLoadError("plugin file " + name + " is a " + toString(p.entry->info.kind) +
                            " plugin, not a " + toString(kind) + " plugin");
    }
    loaded_.push_back(std::move(*p.entry));
    by_path_.push_back(loaded_.size() - 1);
    return loaded_.back();
  }
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slots_[k].presumed == name) probeSlot(k);
  }
  for (const Slot& s : slots_) {
    if (s.entry && loaded_[*s.entry].info.name == name && loaded_[*s.entry].info.kind == kind)
      return loaded_[*s.entry];
  }
  for (const std::size_t i : by_path_) {
    if (loaded_[i].info.name == name && loaded_[i].info.kind == kind) return loaded_[i];
  }
  // Not found: the message lists every plugin, so every file is loaded.
  probeAll();
  std::ostringstream msg;
  msg << "unknown " << toString(kind) << " plugin '" << name << "'";
  for (const PluginEntry& e : plugins_) {
    if (e.info.name == name) {
      msg << " ('" << name << "' is a " << toString(e.info.kind) << " plugin)";
      break;
    }
  }
  std::vector<std::string> names;
  for (const PluginEntry& e : plugins_) {
    if (e.info.kind == kind) names.push_back(e.info.name);
  }
  std::sort(names.begin(), names.end());
  if (const std::string hint = closestName(name, names); !hint.empty())
    msg << " (did you mean '" << hint << "'?)";
  msg << "; available " << toString(kind) << " plugins: ";
  if (names.empty()) msg << "(none)";
  for (std::size_t i = 0; i < names.size(); ++i) msg << (i ? ", " : "") << names[i];
  msg << "; searched:";
  if (path_.empty()) msg << " (no folders)";
  for (const fs::path& d : path_) msg << " " << d.string();
  for (const RejectedPlugin& r : rejected_)
    msg << "; refused " << r.file.string() << ": it " << r.detail;
  throw PluginLoadError(msg.str());
}

namespace {

template <typename Base>
std::shared_ptr<Base> createFrom(const PluginEntry& entry) {
  auto lib = std::static_pointer_cast<dll::shared_library>(entry.library);
  Base* raw = nullptr;
  try {
    raw = lib->get_alias<Base*()>(kCreateSymbol)();
  } catch (const std::exception& e) {
    throw PluginLoadError("plugin '" + entry.info.name + "' (" + entry.file.string() +
                          ") failed to construct: " + e.what());
  }
  if (!raw) {
    throw PluginLoadError("plugin '" + entry.info.name + "' (" + entry.file.string() +
                          ") returned no object");
  }
  // The deleter owns the library, so the object's code stays mapped until it is destroyed.
  return std::shared_ptr<Base>(raw, [lib](Base* p) { delete p; });
}

}  // namespace

template <typename Interface>
std::shared_ptr<Interface> PluginRegistry::create(const std::string& name) {
  return createFrom<Interface>(find(kindOf<Interface>(), name));
}
template std::shared_ptr<Driver> PluginRegistry::create<Driver>(const std::string&);
template std::shared_ptr<LogicalSensor> PluginRegistry::create<LogicalSensor>(const std::string&);
template std::shared_ptr<Sink> PluginRegistry::create<Sink>(const std::string&);
template std::shared_ptr<FusionAlgorithm> PluginRegistry::create<FusionAlgorithm>(
    const std::string&);

}  // namespace gridfuse
