// Files that appear whole or not at all.
//
// Every file of a run folder is written to a temporary name in its final
// folder (`NAME.tmp`) and then renamed over NAME (std::filesystem::rename,
// which is atomic on POSIX within one file system). A run killed at any
// moment leaves either the previous version or the new one, never a partial
// file; at worst a stale `NAME.tmp`, which the next write replaces.
#pragma once

#include <filesystem>
#include <string_view>

namespace polygran {

// The temporary name `path` is written under before the rename.
std::filesystem::path temporary_path(const std::filesystem::path& path);

// Writes `bytes` to temporary_path(path) and renames it to `path`. With
// `durable`, the file is fsync'ed before the rename and its folder after it,
// so that the new content also survives a power cut (not only a killed
// process). Throws std::runtime_error naming the file and the system error.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes,
                           bool durable = false);

// Renames `from` to `to` (replacing `to`), optionally after fsync'ing `from`
// and followed by an fsync of the folder. Throws std::runtime_error naming
// both files.
void commit_file(const std::filesystem::path& from, const std::filesystem::path& to,
                 bool durable = false);

}  // namespace polygran
