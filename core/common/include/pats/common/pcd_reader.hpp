#pragma once
/// \file
/// \brief The one PCD reader of pats: a small, strict reader of PCD v0.7 point-cloud files (the
/// format of the mOSD and PCL scenes) into an OrganizedCloud, with no PCL. Header in ASCII; data
/// `ascii`, `binary` or `binary_compressed` (LZF, field-major).
///
/// Fields x, y, z are required (float32 or float64, one element each; metres in the cloud's own
/// frame, stored as float); NaN and ±Inf are points without a return and read as NaN. Optional:
/// `rgba` or `rgb` (4 bytes, 0x00RRGGBB in the low bytes) and `label` (4-byte integer). Other
/// fields are checked and skipped. Zero padding after the data is accepted (PCL's writer leaves
/// some).
///
/// Every declared size is checked against the bytes the file holds before anything is
/// allocated: binary data must be exactly WIDTH × HEIGHT × point size, ASCII data needs at least
/// two bytes per value, an LZF stream's compressed size must fit in the file and its unpacked
/// size must be the point data's and reachable from that many LZF bytes. A file whose data is
/// all zero bytes (an interrupted copy) is refused. Anything it cannot read exactly is a
/// PcdError whose message starts with the file name. Pure functions; thread-safe.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "pats/common/organized_cloud.hpp"

namespace pats::common {

class PcdError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

/// \brief Files and point data above this many bytes are refused (a 640 × 480 cloud of
/// 32-byte points is 9.8 MB).
inline constexpr std::size_t kMaxPcdBytes = std::size_t{1} << 31;

/// \brief Reads a PCD file. Throws PcdError (unreadable file, malformed header, truncated,
/// oversized or inconsistent data, no x / y / z).
[[nodiscard]] OrganizedCloud readPcd(const std::string& path);
/// \brief Parses PCD bytes held in memory; `name` labels the error messages.
[[nodiscard]] OrganizedCloud parsePcd(std::span<const std::uint8_t> bytes,
                                      const std::string& name = "<memory>");

/// \brief Serialises a cloud as PCD v0.7: fields x y z (float32), then `rgb` and `label`
/// (uint32) when the cloud has them. For test fixtures and small exports.
[[nodiscard]] std::vector<std::uint8_t> writePcd(const OrganizedCloud& cloud,
                                                 PcdEncoding encoding);

/// \brief LZF decompression (the liblzf format PCL uses). Throws PcdError when the stream is
/// corrupt or does not decompress to exactly `expectedSize` bytes; never allocates more than
/// `expectedSize`.
[[nodiscard]] std::vector<std::uint8_t> lzfDecompress(std::span<const std::uint8_t> in,
                                                      std::size_t expectedSize);
/// \brief LZF compression (literal runs and back references), the inverse of lzfDecompress.
[[nodiscard]] std::vector<std::uint8_t> lzfCompress(std::span<const std::uint8_t> in);
/// \brief The most bytes `compressedSize` bytes of LZF can decompress to (a 3-byte back
/// reference yields at most 264 bytes).
[[nodiscard]] std::size_t lzfMaxDecompressedSize(std::size_t compressedSize);

}  // namespace pats::common
