#include "vecusim/vecu/plugin_library.hpp"

#include <dlfcn.h>
#include <stdlib.h>

#include <cstddef>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "vecusim/error.hpp"
#include "vecusim/shared_object.hpp"

namespace vecusim::vecu {
namespace {

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& reason) {
  throw Error(errc::plugin_load, fmt::format("plug-in '{}': {}", file.string(), reason));
}

// The functions every descriptor must have, with where they sit in it.
struct RequiredFunction {
  const char* name;
  std::size_t offset;
  std::size_t size;
};
#define VECUSIM_FUNCTION(member) \
  RequiredFunction { #member, offsetof(Vecu_PluginApi, member), sizeof(Vecu_PluginApi::member) }
constexpr RequiredFunction required_functions[] = {
    VECUSIM_FUNCTION(create),        VECUSIM_FUNCTION(destroy),         VECUSIM_FUNCTION(init),
    VECUSIM_FUNCTION(start_task),    VECUSIM_FUNCTION(end_task),        VECUSIM_FUNCTION(run_task),
    VECUSIM_FUNCTION(rx_indication), VECUSIM_FUNCTION(tx_confirmation), VECUSIM_FUNCTION(get_next_message),
    VECUSIM_FUNCTION(shutdown),      VECUSIM_FUNCTION(last_error),
};
#undef VECUSIM_FUNCTION

bool function_present(const Vecu_PluginApi* api, const RequiredFunction& f) {
  if (api->struct_size < f.offset + f.size) return false;  // beyond what the plug-in filled in
  const auto* bytes = reinterpret_cast<const unsigned char*>(api) + f.offset;
  for (std::size_t i = 0; i < f.size; ++i)
    if (bytes[i] != 0) return true;
  return false;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace

std::optional<std::string> check_descriptor(const Vecu_PluginApi* api, std::uint32_t host_abi_version) {
  if (api == nullptr)
    return fmt::format("{}({}) returned no descriptor: the plug-in does not support the host's ABI version {}",
                       VECU_ENTRY_SYMBOL, host_abi_version, host_abi_version);
  // abi_version is read only once struct_size says it is there.
  constexpr std::size_t header = offsetof(Vecu_PluginApi, abi_version) + sizeof(std::uint32_t);
  if (api->struct_size < header)
    return fmt::format("descriptor struct_size is {} bytes, too small to hold an ABI version", api->struct_size);
  if (api->abi_version != host_abi_version)
    return fmt::format("ABI version mismatch: host has {}, plug-in has {}", host_abi_version, api->abi_version);
  // A descriptor of an earlier SDK ends before the optional functions (abi.h): it is good.
  if (api->struct_size < VECU_PLUGIN_API_SIZE_BASE)
    return fmt::format("descriptor struct_size is {} bytes; ABI version {} needs {} at least", api->struct_size,
                       host_abi_version, VECU_PLUGIN_API_SIZE_BASE);
  if (api->name == nullptr || *api->name == '\0') return std::string("descriptor has no name");
  if (api->version == nullptr) return std::string("descriptor has no version");
  for (const RequiredFunction& f : required_functions)
    if (!function_present(api, f))
      return fmt::format("descriptor lacks the function '{}', required by ABI version {}", f.name, host_abi_version);
  return std::nullopt;
}

PluginLibrary PluginLibrary::load(const std::filesystem::path& file, Isolation isolation) {
  PluginLibrary lib;
  lib.file_ = file;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) refuse(file, "no such file");
  if (auto problem = shared_object_problem(file)) refuse(file, *problem);

  // The dynamic loader gives every dlopen of one path the same library (counted), so a
  // shared load opens the file itself and a private one a copy of it, in a folder of its
  // own so that the file keeps its name.
  std::filesystem::path copy = std::filesystem::absolute(file, ec);
  if (isolation == Isolation::private_copy) {
    std::string pattern = (std::filesystem::temp_directory_path() / "vecusim-plugin-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      refuse(file, fmt::format("cannot create a folder for its private copy in {}",
                               std::filesystem::temp_directory_path().string()));
    lib.copy_dir_ = pattern;
    copy = lib.copy_dir_ / file.filename();
    if (!std::filesystem::copy_file(file, copy, ec))
      refuse(file, fmt::format("cannot copy it to {}: {}", copy.string(), ec.message()));
  }

  lib.handle_ = ::dlopen(copy.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (lib.handle_ == nullptr) {
    const char* why = ::dlerror();
    // dlerror names the copy; the user knows the original.
    refuse(file,
           fmt::format("does not load: {}", replace_all(why ? why : "unknown reason", copy.string(), file.string())));
  }
  ::dlerror();
  void* entry = ::dlsym(lib.handle_, VECU_ENTRY_SYMBOL);
  if (entry == nullptr)
    refuse(file,
           fmt::format("has no entry symbol '{}' (a vECU plug-in defines it with VECU_PLUGIN)", VECU_ENTRY_SYMBOL));
  const auto get_api = reinterpret_cast<Vecu_GetPluginApiFn>(entry);
  const Vecu_PluginApi* api = get_api(VECU_ABI_VERSION);
  if (auto problem = check_descriptor(api, VECU_ABI_VERSION)) refuse(file, *problem);
  lib.api_ = api;
  return lib;
}

PluginLibrary::PluginLibrary(PluginLibrary&& other) noexcept
    : handle_(std::exchange(other.handle_, nullptr)),
      api_(std::exchange(other.api_, nullptr)),
      file_(std::move(other.file_)),
      copy_dir_(std::exchange(other.copy_dir_, {})) {}

PluginLibrary& PluginLibrary::operator=(PluginLibrary&& other) noexcept {
  if (this != &other) {
    release();
    handle_ = std::exchange(other.handle_, nullptr);
    api_ = std::exchange(other.api_, nullptr);
    file_ = std::move(other.file_);
    copy_dir_ = std::exchange(other.copy_dir_, {});
  }
  return *this;
}

PluginLibrary::~PluginLibrary() { release(); }

void PluginLibrary::release() noexcept {
  if (handle_ != nullptr) ::dlclose(handle_);
  handle_ = nullptr;
  api_ = nullptr;
  if (!copy_dir_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(copy_dir_, ec);
    copy_dir_.clear();
  }
}

}  // namespace vecusim::vecu
