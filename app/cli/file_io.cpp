#include "file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace pats::cli {

namespace {

namespace fs = std::filesystem;
using Bytes = std::span<const std::uint8_t>;

std::uint32_t be32(Bytes b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | b[at + 3];
}
std::uint32_t be16(Bytes b, std::size_t at) { return (std::uint32_t{b[at]} << 8) | b[at + 1]; }
std::uint32_t le32(Bytes b, std::size_t at) {
  return b[at] | (std::uint32_t{b[at + 1]} << 8) | (std::uint32_t{b[at + 2]} << 16) |
         (std::uint32_t{b[at + 3]} << 24);
}
std::uint32_t le16(Bytes b, std::size_t at) { return b[at] | (std::uint32_t{b[at + 1]} << 8); }
std::uint32_t le24(Bytes b, std::size_t at) { return le16(b, at) | (std::uint32_t{b[at + 2]} << 16); }

bool startsWith(Bytes b, std::string_view magic) {
  return b.size() >= magic.size() && std::memcmp(b.data(), magic.data(), magic.size()) == 0;
}

constexpr std::string_view kPngMagic{"\x89PNG\r\n\x1a\n", 8};
constexpr std::size_t kPngChunkOverhead = 12;  // length, type, CRC
constexpr std::uint8_t kJpegMarker = 0xFF;
constexpr std::uint8_t kJpegSoi = 0xD8, kJpegEoi = 0xD9, kJpegSos = 0xDA;
constexpr std::uint8_t kJpegRst0 = 0xD0, kJpegRst7 = 0xD7, kJpegTem = 0x01;

/// JPEG start-of-frame markers (C0–CF but DHT C4, JPG C8, DAC CC): they carry the size.
bool isJpegFrame(std::uint8_t m) {
  return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}
bool isStandalone(std::uint8_t m) {
  return m == kJpegSoi || m == kJpegTem || (m >= kJpegRst0 && m <= kJpegRst7);
}

struct JpegWalk {
  std::optional<cv::Size> size;
  std::string truncation;  // empty when the end-of-image marker was reached
};

/// Walks the JPEG's marker segments and, after each start of scan, its entropy-coded data
/// (where 0xFF is always followed by 0x00 or a restart marker) up to the end-of-image marker.
JpegWalk walkJpeg(Bytes b) {
  JpegWalk walk;
  std::size_t at = 2;  // after SOI
  while (true) {
    while (at < b.size() && b[at] == kJpegMarker && at + 1 < b.size() && b[at + 1] == kJpegMarker)
      ++at;  // fill bytes
    if (at + 1 >= b.size()) {
      walk.truncation = "the JPEG data ends before its end-of-image marker";
      return walk;
    }
    if (b[at] != kJpegMarker) {
      walk.truncation = "the JPEG data is corrupt (no marker where one must be)";
      return walk;
    }
    const std::uint8_t m = b[at + 1];
    if (m == kJpegEoi) return walk;
    if (isStandalone(m)) {
      at += 2;
      continue;
    }
    if (at + 4 > b.size()) {
      walk.truncation = "the JPEG data ends inside a marker segment";
      return walk;
    }
    const std::size_t length = be16(b, at + 2);
    const std::size_t next = at + 2 + length;
    if (length < 2 || next > b.size()) {
      walk.truncation = "the JPEG data ends inside a marker segment";
      return walk;
    }
    if (isJpegFrame(m) && length >= 7 && !walk.size)
      walk.size = cv::Size(static_cast<int>(be16(b, at + 7)), static_cast<int>(be16(b, at + 5)));
    at = next;
    if (m != kJpegSos) continue;
    // Entropy-coded data: up to the next marker that is not a stuffed byte or a restart.
    while (at + 1 < b.size()) {
      if (b[at] == kJpegMarker && b[at + 1] != 0 &&
          !(b[at + 1] >= kJpegRst0 && b[at + 1] <= kJpegRst7) && b[at + 1] != kJpegMarker)
        break;
      ++at;
    }
  }
}

/// PNG chunks: length, type, data, CRC; the image ends with IEND.
std::string pngTruncation(Bytes b) {
  std::size_t at = kPngMagic.size();
  while (at + kPngChunkOverhead <= b.size()) {
    const std::size_t length = be32(b, at);
    if (length > b.size() - at - kPngChunkOverhead) break;
    if (std::memcmp(b.data() + at + 4, "IEND", 4) == 0) return {};
    at += kPngChunkOverhead + length;
  }
  return "the PNG data ends before its IEND chunk";
}

/// The next whitespace-separated number of a PNM header (comments skipped); -1 when absent.
long pnmNumber(Bytes b, std::size_t& at) {
  while (at < b.size()) {
    if (b[at] == '#') {
      while (at < b.size() && b[at] != '\n') ++at;
    } else if (std::isspace(b[at])) {
      ++at;
    } else {
      break;
    }
  }
  long v = 0;
  const std::size_t start = at;
  constexpr long kMaxPnmDimension = 1L << 30;
  while (at < b.size() && std::isdigit(b[at]) && v < kMaxPnmDimension) v = v * 10 + (b[at++] - '0');
  return at > start ? v : -1;
}

std::optional<cv::Size> tiffSize(Bytes b) {
  const bool little = b[0] == 'I';
  const auto u16 = [&](std::size_t at) { return little ? le16(b, at) : be16(b, at); };
  const auto u32 = [&](std::size_t at) { return little ? le32(b, at) : be32(b, at); };
  constexpr std::uint32_t kTagWidth = 256, kTagHeight = 257, kTypeShort = 3;
  constexpr std::size_t kEntryBytes = 12;
  const std::size_t ifd = u32(4);
  if (ifd + 2 > b.size()) return std::nullopt;
  const std::size_t entries = u16(ifd);
  long width = -1, height = -1;
  for (std::size_t k = 0; k < entries; ++k) {
    const std::size_t e = ifd + 2 + k * kEntryBytes;
    if (e + kEntryBytes > b.size()) break;
    const std::uint32_t tag = u16(e);
    const std::uint32_t value = u16(e + 2) == kTypeShort ? u16(e + 8) : u32(e + 8);
    if (tag == kTagWidth) width = value;
    if (tag == kTagHeight) height = value;
  }
  if (width < 0 || height < 0) return std::nullopt;
  return cv::Size(static_cast<int>(width), static_cast<int>(height));
}

std::optional<cv::Size> webpSize(Bytes b) {
  constexpr std::size_t kChunk = 12;  // after "RIFF" size "WEBP"
  if (b.size() < kChunk + 18) return std::nullopt;
  const auto fourcc = [&](const char* c) { return std::memcmp(b.data() + kChunk, c, 4) == 0; };
  constexpr std::uint32_t k14Bits = 0x3FFF;
  if (fourcc("VP8X"))
    return cv::Size(static_cast<int>(le24(b, 24) + 1), static_cast<int>(le24(b, 27) + 1));
  if (fourcc("VP8 "))
    return cv::Size(static_cast<int>(le16(b, 26) & k14Bits), static_cast<int>(le16(b, 28) & k14Bits));
  if (fourcc("VP8L")) {
    const std::uint32_t bits = le32(b, 21);
    return cv::Size(static_cast<int>((bits & k14Bits) + 1),
                    static_cast<int>(((bits >> 14) & k14Bits) + 1));
  }
  return std::nullopt;
}

std::string systemError(const fs::path& path, const char* what, int err) {
  return path.string() + ": " + what + ": " + std::strerror(err);
}

}  // namespace

std::optional<cv::Size> imageHeaderSize(Bytes b) {
  constexpr std::size_t kPngIhdrEnd = 24, kBmpHeader = 26, kTiffHeader = 8;
  if (startsWith(b, kPngMagic)) {
    if (b.size() < kPngIhdrEnd) return std::nullopt;
    return cv::Size(static_cast<int>(std::min<std::uint32_t>(be32(b, 16), INT32_MAX)),
                    static_cast<int>(std::min<std::uint32_t>(be32(b, 20), INT32_MAX)));
  }
  if (b.size() >= 2 && b[0] == kJpegMarker && b[1] == kJpegSoi) return walkJpeg(b).size;
  if (startsWith(b, "BM") && b.size() >= kBmpHeader) {
    const auto w = static_cast<std::int32_t>(le32(b, 18));
    const auto h = static_cast<std::int32_t>(le32(b, 22));
    if (w == INT32_MIN || h == INT32_MIN) return cv::Size(INT32_MAX, INT32_MAX);
    return cv::Size(std::abs(w), std::abs(h));
  }
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '7') {
    std::size_t at = 2;
    const long w = pnmNumber(b, at), h = pnmNumber(b, at);
    if (w < 0 || h < 0) return std::nullopt;
    return cv::Size(static_cast<int>(std::min<long>(w, INT32_MAX)),
                    static_cast<int>(std::min<long>(h, INT32_MAX)));
  }
  if (b.size() >= kTiffHeader && (startsWith(b, "II*\0") || startsWith(b, "MM\0*")))
    return tiffSize(b);
  if (startsWith(b, "RIFF") && b.size() >= 12 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
    return webpSize(b);
  return std::nullopt;
}

std::string imageTruncation(Bytes b) {
  if (startsWith(b, kPngMagic)) return pngTruncation(b);
  if (b.size() >= 2 && b[0] == kJpegMarker && b[1] == kJpegSoi) return walkJpeg(b).truncation;
  return {};
}

cv::Mat readImage(const fs::path& path, int flags) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw FileError(path.string() + ": cannot read: " + ec.message());
  if (size > kMaxImageFileBytes)
    throw FileError(path.string() + ": the file is " + std::to_string(size) +
                    " bytes, more than pats reads (" + std::to_string(kMaxImageFileBytes) + ")");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(systemError(path, "cannot open", errno));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw FileError(path.string() + ": read error");
  if (const auto dims = imageHeaderSize(bytes)) {
    const std::int64_t pixels = std::int64_t{dims->width} * dims->height;
    if (pixels > kMaxImagePixels)
      throw FileError(path.string() + ": " + std::to_string(dims->width) + " x " +
                      std::to_string(dims->height) + " pixels is more than pats reads (" +
                      std::to_string(kMaxImagePixels / 1'000'000) + " megapixels)");
  }
  if (const std::string why = imageTruncation(bytes); !why.empty())
    throw FileError(path.string() + ": not a readable image: truncated (" + why + ")");
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, flags);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) throw FileError(path.string() + ": not a readable image");
  return image;
}

cv::Mat readImageOrNote(const fs::path& path, int flags, std::vector<std::string>& errors) {
  try {
    return readImage(path, flags);
  } catch (const FileError& e) {
    errors.push_back(e.what());
    return {};
  }
}

void writeFile(const fs::path& path, Bytes bytes) {
  constexpr mode_t kFileMode = 0666;  // the umask applies
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, kFileMode);
  if (fd < 0) throw FileError(systemError(path, "cannot write", errno));
  std::size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : EIO;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0) return;
  std::error_code ec;
  if (fs::is_regular_file(fs::symlink_status(path, ec))) fs::remove(path, ec);
  throw FileError(systemError(path, "cannot write", err));
}

void writeFile(const fs::path& path, const std::string& text) {
  writeFile(path, Bytes(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

void writeImage(const fs::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> encoded;
  bool ok = false;
  try {
    const std::string ext = path.has_extension() ? path.extension().string() : ".png";
    ok = cv::imencode(ext, image, encoded);
  } catch (const cv::Exception& e) {
    throw FileError(path.string() + ": cannot encode the image: " + e.err);
  }
  if (!ok) throw FileError(path.string() + ": cannot encode the image");
  writeFile(path, encoded);
}

}  // namespace pats::cli
