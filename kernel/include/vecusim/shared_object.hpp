// A shared object checked before the dynamic loader maps it. dlopen() maps every loadable
// segment of an ELF file to the size its program header declares; in a file cut short
// (a copy that stopped half-way, a truncated download), the pages past the end are not
// there and the first access to them kills the process with SIGBUS, without a message.
// Checking the headers against the file's size first turns that into an error that says
// which file and what is missing. Used for vECU plug-ins and FMU binaries.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace vecusim {

/// Why `file` cannot be a shared object for this host, or nothing when its headers hold:
/// an ELF header of a 64-bit little-endian file (x86-64), and program headers, loadable
/// segments and section headers that all lie inside the file.
std::optional<std::string> shared_object_problem(const std::filesystem::path& file);

}  // namespace vecusim
