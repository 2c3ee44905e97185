// Reading an input file (spec, mesh, checkpoint) whole, safely: only a regular file, and only up
// to a size limit, so that a FIFO cannot block the program, /dev/urandom cannot fill memory and
// a huge file is refused before it is read. Errors start with the path.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace lg {

class input_file_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr uint64_t max_spec_bytes = 64ull << 20;  // 64 MiB: far beyond any hand-written spec
constexpr uint64_t max_mesh_bytes = 1ull << 30;   // 1 GiB: about 20 million binary STL facets

// The file's bytes. `what` names the kind of file in the size message ("a mesh file may be at
// most 1 GiB"). Throws input_file_error "PATH: reason": no such file, too many levels of
// symbolic links, is not a regular file (a directory, a FIFO, ...), too large, unreadable.
std::string read_input_file(const std::string& path, uint64_t max_bytes, const std::string& what);

// "1 GiB", "64 MiB", "2.1 GB": sizes as the messages above print them.
std::string byte_size_text(uint64_t bytes);

}  // namespace lg
