#pragma once
/// \file
/// \brief A small, strict reader of PCD v0.7 point-cloud files (the format of the mOSD scenes),
/// so the click benchmark needs no PCL. Header in ASCII; data `ascii`, `binary` or
/// `binary_compressed` (LZF, field-major). Zero padding after the data is accepted (PCL's writer
/// leaves some); anything else it cannot read exactly is a PcdError with the file name and the
/// reason. Pure functions; thread-safe.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pats::session {

class PcdError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

struct PcdField {
  std::string name;
  int size = 0;     ///< bytes per element: 1, 2, 4 or 8
  char type = 'F';  ///< 'F' float, 'U' unsigned, 'I' signed
  int count = 1;    ///< elements
  int offset = 0;   ///< byte offset inside a point
};

/// Points stored point-major (array of structs), `pointStep` bytes each, in file order (row
/// after row for an organized cloud: point (u, v) is index v·width + u).
struct PcdCloud {
  int width = 0;
  int height = 0;  ///< 1 for an unorganized cloud
  std::vector<PcdField> fields;
  int pointStep = 0;
  PcdEncoding encoding = PcdEncoding::kBinary;
  std::vector<std::uint8_t> data;

  std::size_t pointCount() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  bool organized() const { return height > 1; }
  /// The field called `name`; nullptr when absent.
  const PcdField* field(std::string_view name) const;
  /// Element `element` of `f` at point `index`, reinterpreted as T (sizeof(T) must equal
  /// f.size; the caller checks the type). No bounds check beyond a debug assertion.
  template <class T>
  T value(std::size_t index, const PcdField& f, int element = 0) const {
    T out;
    std::memcpy(&out, data.data() + index * static_cast<std::size_t>(pointStep) +
                          static_cast<std::size_t>(f.offset) +
                          static_cast<std::size_t>(element) * sizeof(T),
                sizeof(T));
    return out;
  }
};

/// Reads a PCD file. Throws PcdError (unreadable file, malformed header, truncated or
/// inconsistent data).
PcdCloud readPcd(const std::string& path);
/// Parses PCD bytes held in memory; `name` only labels the error messages.
PcdCloud parsePcd(std::span<const std::uint8_t> bytes, const std::string& name = "<memory>");

/// LZF decompression (the liblzf format PCL uses). Throws PcdError when the stream is corrupt or
/// does not decompress to exactly `expectedSize` bytes.
std::vector<std::uint8_t> lzfDecompress(std::span<const std::uint8_t> in,
                                        std::size_t expectedSize);
/// LZF compression (literal runs and back references), the inverse of lzfDecompress; used to
/// write test fixtures.
std::vector<std::uint8_t> lzfCompress(std::span<const std::uint8_t> in);

/// Serialises a cloud as PCD v0.7 with the given encoding (test fixtures, small exports).
std::vector<std::uint8_t> writePcd(const PcdCloud& cloud, PcdEncoding encoding);

}  // namespace pats::session
