// Output files appear whole or not at all: write to a temporary file beside
// the target, flush, then rename over it. A failed run leaves nothing behind.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tools {

// Throws ToolError on any failure; the temporary file is removed.
void WriteFileAtomically(const std::string& path, const void* data, std::size_t size);
void WriteFileAtomically(const std::string& path, const std::string& text);

// Throws ToolError naming the file when it is missing or unreadable.
std::vector<std::uint8_t> ReadBinaryFile(const std::string& path);
std::string ReadTextFile(const std::string& path);

}  // namespace tools
