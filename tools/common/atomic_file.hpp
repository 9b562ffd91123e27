// Output files appear whole or not at all: write to a temporary file beside
// the target, flush, then rename over it. A failed run leaves nothing behind:
// not on a write error, not when the file size limit (ulimit -f, SIGXFSZ) is
// hit, not when SIGINT, SIGTERM or SIGHUP ends the program mid-write.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tools {

// Throws ToolError on any failure; the temporary file is removed. A `path`
// that is a symbolic link is written through: the link stays and its target
// (created if missing, as cp does) gets the new content. A directory is
// refused. One write at a time (a mutex serialises callers).
void WriteFileAtomically(const std::string& path, const void* data, std::size_t size);
void WriteFileAtomically(const std::string& path, const std::string& text);

// The file a write to `path` replaces: `path` with symbolic links in its last
// component followed (relative targets from the link's folder). Throws
// ToolError on a link loop.
std::string ResolveOutputPath(const std::string& path);

// Throws ToolError naming the file when it is missing, unreadable, a
// directory or not a regular file (a device or FIFO could block or never end).
std::vector<std::uint8_t> ReadBinaryFile(const std::string& path);
std::string ReadTextFile(const std::string& path);

namespace detail {
// Test seam: called once the temporary file is written and closed, just
// before it is renamed into place (tests raise a signal there). nullptr: none.
void SetBeforeRenameHookForTest(void (*hook)());
}  // namespace detail

}  // namespace tools
