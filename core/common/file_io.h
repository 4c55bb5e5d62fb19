#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/common/result.h"

namespace apfplan {

/// Reads a whole file; fails with "PATH: cannot read: REASON" or when it exceeds max_bytes.
Result<std::string> read_file(const std::filesystem::path& path, std::size_t max_bytes);

/// Writes a file whole or not at all: the bytes go to a temporary name in the same directory,
/// are flushed, and the temporary is renamed over `path`. Parent directories are created.
Status write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Lower-case hex SHA-256 of the bytes (OpenSSL).
std::string sha256_hex(std::string_view bytes);

}  // namespace apfplan
