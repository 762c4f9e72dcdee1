#include "vecusim/results.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "vecusim/error.hpp"

namespace vecusim {

ResultFiles::ResultFiles(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error(errc::io_failed, fmt::format("cannot create result folder '{}': {}", dir_.string(), ec.message()));
  // A summary left by an earlier run must not describe this one.
  std::filesystem::remove(dir_ / "summary.json", ec);
}

ResultFiles::~ResultFiles() {
  // Files that were never committed keep their temporary names; close them.
  for (File& f : files_)
    if (f.stream) f.stream->close();
}

std::ofstream& ResultFiles::open(std::string_view name) {
  for (const File& f : files_)
    if (f.name == name) throw Error(errc::io_failed, fmt::format("result file '{}' is opened twice", name));
  File f{std::string(name), dir_ / fmt::format(".{}.partial", name), nullptr};
  f.stream = std::make_unique<std::ofstream>(f.temp, std::ios::binary | std::ios::trunc);
  if (!*f.stream) throw Error(errc::io_failed, fmt::format("cannot write '{}'", f.temp.string()));
  files_.push_back(std::move(f));
  return *files_.back().stream;
}

void ResultFiles::write_now(std::string_view name, std::string_view content) {
  const auto temp = dir_ / fmt::format(".{}.partial", name);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw Error(errc::io_failed, fmt::format("cannot write '{}'", temp.string()));
  }
  std::error_code ec;
  std::filesystem::rename(temp, dir_ / name, ec);
  if (ec) throw Error(errc::io_failed, fmt::format("cannot rename '{}': {}", temp.string(), ec.message()));
  written_.emplace_back(name);
}

void ResultFiles::commit() {
  for (File& f : files_) {
    if (!f.stream) continue;
    f.stream->close();
    const bool ok = !f.stream->fail();
    f.stream.reset();
    if (!ok) throw Error(errc::io_failed, fmt::format("writing '{}' failed", (dir_ / f.name).string()));
    std::error_code ec;
    std::filesystem::rename(f.temp, dir_ / f.name, ec);
    if (ec) throw Error(errc::io_failed, fmt::format("cannot rename '{}': {}", f.temp.string(), ec.message()));
  }
}

void ResultFiles::remove_unwritten(std::span<const std::string_view> names) {
  for (std::string_view name : names) {
    const bool ours = std::any_of(files_.begin(), files_.end(), [&](const File& f) { return f.name == name; }) ||
                      std::find(written_.begin(), written_.end(), name) != written_.end();
    if (ours) continue;
    std::error_code ec;
    std::filesystem::remove(dir_ / name, ec);
    if (ec) throw Error(errc::io_failed, fmt::format("cannot remove '{}' of an earlier run: {}", (dir_ / name).string(), ec.message()));
  }
}

}  // namespace vecusim
