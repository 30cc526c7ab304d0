#include "core/grid/map_loader.h"

#include <png.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "absl/functional/function_ref.h"
#include "core/common/status_macros.h"

namespace relayplan {
namespace {

// Files larger than this are refused before reading (a P2 image of
// kMaxGridCells five-digit samples stays below it).
constexpr int64_t kMaxFileBytes = int64_t{2} << 30;

absl::Status FileError(const std::string& name, const std::string& reason) {
  return absl::InvalidArgumentError(name + ": " + reason);
}

std::string DimensionsLimitReason(int64_t width, int64_t height) {
  return "absurd dimensions " + std::to_string(width) + " x " + std::to_string(height) +
         " (more than " + std::to_string(kMaxGridCells) + " cells)";
}

// A whole file in memory (not zero-filled first: maps are megabytes).
struct FileBytes {
  std::unique_ptr<char[]> data;
  size_t size = 0;
  std::string_view view() const { return std::string_view(data.get(), size); }
};

absl::StatusOr<FileBytes> ReadWholeFile(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) return FileError(path, "file not found");
  if (std::filesystem::is_directory(status)) return FileError(path, "is a directory, not a file");
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return FileError(path, std::string("cannot open: ") + std::strerror(errno));
  FileBytes contents;
  absl::Status result;
  if (std::fseek(file, 0, SEEK_END) != 0) {
    result = FileError(path, "cannot seek");
  } else {
    const long size = std::ftell(file);
    if (size < 0) {
      result = FileError(path, "cannot tell its size");
    } else if (size > kMaxFileBytes) {
      result = FileError(path, "file of " + std::to_string(size) + " bytes is too large");
    } else {
      std::rewind(file);
      contents.size = static_cast<size_t>(size);
      contents.data = std::make_unique_for_overwrite<char[]>(contents.size + 1);
      if (size > 0 && std::fread(contents.data.get(), 1, contents.size, file) != contents.size) {
        result = FileError(path, "read error");
      }
    }
  }
  std::fclose(file);
  if (!result.ok()) return result;
  return contents;
}

// ----------------------------------------------------------------------------
// Decoded images.

// Samples row by row from the top, `channels` per pixel: 1 grey, 2 grey+alpha,
// 3 RGB, 4 RGBA; each sample in 0..maxval. Samples of maxval < 256 are bytes
// at `bytes`; wider ones are big-endian byte pairs at `bytes`, or, when
// `bytes` is null, values in `wide`. `bytes` points into the caller's file
// buffer.
struct DecodedImage {
  int width = 0;
  int height = 0;
  int channels = 1;
  uint32_t maxval = 255;
  const unsigned char* bytes = nullptr;
  std::vector<uint16_t> wide;
};

int8_t ClassifyAverage(double average, bool transparent, const RosMapMetadata& m) {
  if (m.negate) average = 255.0 - average;
  if (m.mode == MapMode::kRaw) {
    const int value = static_cast<int>(average);
    return value > 100 ? int8_t{-1} : static_cast<int8_t>(value);
  }
  const double occ = (255.0 - average) / 255.0;
  if (occ > m.occupied_thresh) return 100;
  if (occ < m.free_thresh) return 0;
  if (m.mode == MapMode::kTrinary || transparent) return -1;
  const double ratio = (occ - m.free_thresh) / (m.occupied_thresh - m.free_thresh);
  return static_cast<int8_t>(static_cast<int>(99.0 * ratio));
}

// The channel average on map_server's 0..255 scale.
double ScaledAverage(uint32_t sum, int count, uint32_t maxval) {
  if (maxval == 255) return sum / static_cast<double>(count);
  return (sum / static_cast<double>(count)) * 255.0 / maxval;
}

// Applies map_server's rules to one image row at a time, so that a decoder
// never holds more than a row of samples beside the occupancy it makes.
class RowClassifier {
 public:
  RowClassifier(int width, int channels, uint32_t maxval, const RosMapMetadata& metadata)
      : width_(static_cast<size_t>(width)), channels_(channels), maxval_(maxval), metadata_(metadata) {
    if (channels_ == 1) {
      table_.resize(maxval_ + 1);
      for (uint32_t s = 0; s <= maxval_; ++s) {
        table_[s] = ClassifyAverage(ScaledAverage(s, 1, maxval_), false, metadata_);
      }
    }
  }

  template <typename Sample>
  void Classify(const Sample* in, int8_t* out) const {
    if (channels_ == 1) {
      for (size_t i = 0; i < width_; ++i) out[i] = table_[in[i]];
      return;
    }
    const bool has_alpha = channels_ == 2 || channels_ == 4;
    const bool trinary = metadata_.mode == MapMode::kTrinary;
    for (size_t i = 0; i < width_; ++i) {
      const Sample* p = in + i * channels_;
      uint32_t sum = 0;
      int count = 0;
      uint32_t alpha = maxval_;
      if (channels_ == 2) {
        // SDL_image expands grey+alpha to RGBA: (g, g, g, a).
        alpha = p[1];
        sum = 3u * p[0];
        count = 3;
      } else {
        for (int k = 0; k < 3; ++k) sum += p[k];
        count = 3;
        if (channels_ == 4) alpha = p[3];
      }
      if (has_alpha && trinary) {
        sum += alpha;
        ++count;
      }
      out[i] = ClassifyAverage(ScaledAverage(sum, count, maxval_), has_alpha && alpha == 0, metadata_);
    }
  }

  // A row of big-endian 16-bit samples.
  void ClassifyBigEndian16(const unsigned char* in, int8_t* out) {
    wide_row_.resize(width_ * channels_);
    for (size_t i = 0; i < wide_row_.size(); ++i) {
      wide_row_[i] = static_cast<uint16_t>((in[2 * i] << 8) | in[2 * i + 1]);
    }
    Classify(wide_row_.data(), out);
  }

 private:
  size_t width_;
  int channels_;
  uint32_t maxval_;
  const RosMapMetadata& metadata_;
  std::vector<int8_t> table_;       // grey: sample -> occupancy
  std::vector<uint16_t> wide_row_;  // scratch for ClassifyBigEndian16
};

// An empty message of the image's size; file row r becomes grid row
// height - 1 - r (RowOf).
OccupancyMessage EmptyMessage(int width, int height, const RosMapMetadata& metadata) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = metadata.resolution;
  message.origin = metadata.origin;
  message.data.resize(static_cast<size_t>(width) * height);
  return message;
}

int8_t* RowOf(OccupancyMessage& message, int64_t file_row) {
  return message.data.data() + (message.height - 1 - file_row) * static_cast<size_t>(message.width);
}

OccupancyMessage MessageFromImage(const DecodedImage& image, const RosMapMetadata& metadata) {
  OccupancyMessage message = EmptyMessage(image.width, image.height, metadata);
  RowClassifier classifier(image.width, image.channels, image.maxval, metadata);
  const size_t samples_per_row = static_cast<size_t>(image.width) * image.channels;
  for (int row = 0; row < image.height; ++row) {
    int8_t* out = RowOf(message, row);
    if (image.bytes == nullptr) {
      classifier.Classify(image.wide.data() + row * samples_per_row, out);
    } else if (image.maxval < 256) {
      classifier.Classify(image.bytes + row * samples_per_row, out);
    } else {
      classifier.ClassifyBigEndian16(image.bytes + 2 * row * samples_per_row, out);
    }
  }
  return message;
}

// ----------------------------------------------------------------------------
// PGM (P5 and P2).

class PgmHeaderReader {
 public:
  explicit PgmHeaderReader(std::string_view bytes) : bytes_(bytes) {}

  size_t position() const { return position_; }
  void set_position(size_t position) { position_ = position; }

  // Skips whitespace and '#' comments (to the end of their line).
  void SkipSpaceAndComments() {
    while (position_ < bytes_.size()) {
      const char c = bytes_[position_];
      if (c == '#') {
        while (position_ < bytes_.size() && bytes_[position_] != '\n' && bytes_[position_] != '\r') {
          ++position_;
        }
      } else if (IsSpace(c)) {
        ++position_;
      } else {
        break;
      }
    }
  }

  // Reads an unsigned decimal token after optional space and comments. Returns
  // false when none is there; `too_large` when it exceeds `limit`.
  bool ReadNumber(uint64_t limit, uint64_t& value, bool& too_large) {
    SkipSpaceAndComments();
    too_large = false;
    value = 0;
    const size_t start = position_;
    while (position_ < bytes_.size() && bytes_[position_] >= '0' && bytes_[position_] <= '9') {
      if (!too_large) {
        value = value * 10 + static_cast<uint64_t>(bytes_[position_] - '0');
        if (value > limit) too_large = true;
      }
      ++position_;
    }
    if (position_ == start) return false;
    // A token ends at whitespace, a comment or the end of the file.
    return position_ == bytes_.size() || IsSpace(bytes_[position_]) || bytes_[position_] == '#';
  }

  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

 private:
  std::string_view bytes_;
  size_t position_ = 0;
};

absl::StatusOr<DecodedImage> DecodePgm(std::string_view bytes, const std::string& name) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    return FileError(name, "wrong magic number: not a PGM (P5/P2) or PNG image");
  }
  const bool binary = bytes[1] == '5';
  PgmHeaderReader reader(bytes);
  reader.set_position(2);
  if (reader.position() < bytes.size() && !PgmHeaderReader::IsSpace(bytes[2]) && bytes[2] != '#') {
    return FileError(name, "wrong magic number: not a PGM (P5/P2) or PNG image");
  }
  constexpr uint64_t kDimensionLimit = uint64_t{1} << 31;
  uint64_t width = 0, height = 0, maxval = 0;
  bool too_large = false;
  if (!reader.ReadNumber(kDimensionLimit, width, too_large)) return FileError(name, "truncated or malformed PGM header (width)");
  if (too_large) return FileError(name, "absurd PGM width");
  if (!reader.ReadNumber(kDimensionLimit, height, too_large)) return FileError(name, "truncated or malformed PGM header (height)");
  if (too_large) return FileError(name, "absurd PGM height");
  if (!reader.ReadNumber(65535, maxval, too_large)) return FileError(name, "truncated or malformed PGM header (maxval)");
  if (too_large || maxval == 0) return FileError(name, "PGM maxval must be 1..65535, got " + std::to_string(maxval));
  if (width == 0 || height == 0) {
    return FileError(name, "PGM dimensions must be at least 1 x 1, got " + std::to_string(width) + " x " +
                               std::to_string(height));
  }
  const uint64_t cells = width * height;
  if (cells > static_cast<uint64_t>(kMaxGridCells)) {
    return FileError(name, DimensionsLimitReason(static_cast<int64_t>(width), static_cast<int64_t>(height)));
  }
  DecodedImage image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.channels = 1;
  image.maxval = static_cast<uint32_t>(maxval);
  if (binary) {
    // Exactly one whitespace byte separates maxval from the raster.
    size_t position = reader.position();
    if (position >= bytes.size()) return FileError(name, "truncated: no pixel data");
    ++position;
    const uint64_t sample_bytes = maxval < 256 ? 1 : 2;
    const uint64_t needed = cells * sample_bytes;
    const uint64_t available = bytes.size() - position;
    if (available < needed) {
      return FileError(name, "truncated: pixel data has " + std::to_string(available) + " bytes, " +
                                 std::to_string(width) + " x " + std::to_string(height) + " needs " +
                                 std::to_string(needed));
    }
    const auto* raster = reinterpret_cast<const unsigned char*>(bytes.data() + position);
    image.bytes = raster;  // a view into the caller's buffer, read row by row
    if (maxval != 255 && maxval != 65535) {
      for (uint64_t i = 0; i < cells; ++i) {
        const uint32_t sample =
            sample_bytes == 1 ? raster[i] : static_cast<uint32_t>((raster[2 * i] << 8) | raster[2 * i + 1]);
        if (sample > maxval) {
          return FileError(name, "sample " + std::to_string(sample) + " at pixel " + std::to_string(i) +
                                     " exceeds maxval " + std::to_string(maxval));
        }
      }
    }
    return image;
  }
  // P2: each sample takes at least two bytes ("0 "), except possibly the last.
  const uint64_t remaining = bytes.size() - reader.position();
  if (cells > remaining / 2 + 1) {
    return FileError(name, "truncated: " + std::to_string(remaining) + " bytes cannot hold " +
                               std::to_string(cells) + " samples");
  }
  image.wide.resize(cells);
  for (uint64_t i = 0; i < cells; ++i) {
    uint64_t value = 0;
    if (!reader.ReadNumber(65535, value, too_large)) {
      reader.SkipSpaceAndComments();
      if (reader.position() >= bytes.size()) {
        return FileError(name, "truncated: found " + std::to_string(i) + " samples, expected " + std::to_string(cells));
      }
      return FileError(name, "malformed sample " + std::to_string(i) + " in the P2 raster");
    }
    if (too_large || value > maxval) {
      return FileError(name, "sample " + std::to_string(i) + " exceeds maxval " + std::to_string(maxval));
    }
    image.wide[i] = static_cast<uint16_t>(value);
  }
  return image;
}

// ----------------------------------------------------------------------------
// PNG through libpng. libpng reports errors by longjmp; each function that
// calls into libpng sets its own jump point and keeps only trivially
// destructible locals, and the png structures are owned by the caller.

struct PngSource {
  const unsigned char* data = nullptr;
  size_t size = 0;
  size_t offset = 0;
};

struct PngError {
  char message[256] = {0};
};

void PngReadCallback(png_structp png, png_bytep out, png_size_t length) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (source->size - source->offset < length) png_error(png, "truncated file");
  std::memcpy(out, source->data + source->offset, length);
  source->offset += length;
}

[[noreturn]] void PngErrorCallback(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof(error->message), "%s", message != nullptr ? message : "libpng error");
  png_longjmp(png, 1);
}

void PngWarningCallback(png_structp, png_const_charp) {}

struct PngHeader {
  uint32_t width = 0;
  uint32_t height = 0;
  int channels = 0;
  int bit_depth = 0;
  bool interlaced = false;
  size_t row_bytes = 0;       // after the transforms
  uint64_t filtered_bytes = 0;  // the inflated image data: (raw row + filter byte) x height
};

// Limits on what libpng may allocate for chunks before the image data (the
// palette and tRNS are at most 1 KiB; every other ancillary chunk is skipped
// unread, so a chunk that claims gigabytes costs nothing).
constexpr png_alloc_size_t kPngChunkMallocMax = png_alloc_size_t{1} << 20;
constexpr png_uint_32 kPngChunkCacheMax = 16;
// Deflate cannot expand data more than 1032 to 1 (zlib's technical details);
// a PNG whose image data cannot fit in its compressed bytes is refused
// before anything of the image's size is allocated.
constexpr uint64_t kDeflateMaxRatio = 1032;

bool ReadPngHeader(png_structp png, png_infop info, PngHeader* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, 1u << 30, 1u << 30);
  png_set_chunk_malloc_max(png, kPngChunkMallocMax);
  png_set_chunk_cache_max(png, kPngChunkCacheMax);
  // Ignore every chunk but IHDR, PLTE, tRNS, IDAT and IEND (libpng's meaning
  // of a negative count): text, ICC profiles, gamma and so on are not read.
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  header->filtered_bytes =
      (uint64_t{png_get_image_width(png, info)} * png_get_channels(png, info) * bit_depth + 7) / 8 + 1;
  header->filtered_bytes *= png_get_image_height(png, info);
  header->interlaced = png_get_interlace_type(png, info) != PNG_INTERLACE_NONE;
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (header->interlaced) png_set_interlace_handling(png);
  png_read_update_info(png, info);
  header->width = png_get_image_width(png, info);
  header->height = png_get_image_height(png, info);
  header->channels = png_get_channels(png, info);
  header->bit_depth = png_get_bit_depth(png, info);
  header->row_bytes = png_get_rowbytes(png, info);
  return true;
}

// An interlaced image needs every row at once (each pass fills some pixels of
// many rows).
bool ReadPngImage(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  return true;
}

// A non-interlaced image is read one row at a time into `row`, each handed to
// `sink(file_row)` before the next is decoded.
bool ReadPngRowByRow(png_structp png, png_bytep row, uint32_t height, absl::FunctionRef<void(uint32_t)> sink) {
  if (setjmp(png_jmpbuf(png))) return false;
  for (uint32_t r = 0; r < height; ++r) {
    png_read_row(png, row, nullptr);
    sink(r);
  }
  return true;
}

class PngReadGuard {
 public:
  PngReadGuard(png_structp png, png_infop info) : png_(png), info_(info) {}
  ~PngReadGuard() { png_destroy_read_struct(&png_, info_ != nullptr ? &info_ : nullptr, nullptr); }
  PngReadGuard(const PngReadGuard&) = delete;
  PngReadGuard& operator=(const PngReadGuard&) = delete;

 private:
  png_structp png_;
  png_infop info_;
};

// Decodes a PNG and applies map_server's rules. Memory beyond the occupancy
// itself: one row of samples (an interlaced image: all of them), and nothing
// of the declared size before the declaration is checked against the grid
// limit and against what the file's compressed bytes can hold.
absl::StatusOr<OccupancyMessage> DecodePng(std::string_view bytes, const RosMapMetadata& metadata,
                                           const std::string& name) {
  PngSource source;
  source.data = reinterpret_cast<const unsigned char*>(bytes.data());
  source.size = bytes.size();
  PngError error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, PngErrorCallback, PngWarningCallback);
  if (png == nullptr) return absl::ResourceExhaustedError(name + ": cannot allocate a PNG decoder");
  png_infop info = png_create_info_struct(png);
  PngReadGuard guard(png, info);
  if (info == nullptr) return absl::ResourceExhaustedError(name + ": cannot allocate a PNG decoder");
  png_set_read_fn(png, &source, PngReadCallback);

  PngHeader header;
  if (!ReadPngHeader(png, info, &header)) return FileError(name, std::string("bad PNG: ") + error.message);
  if (header.width == 0 || header.height == 0) return FileError(name, "bad PNG: empty image");
  if (uint64_t{header.width} * header.height > static_cast<uint64_t>(kMaxGridCells)) {
    return FileError(name, DimensionsLimitReason(header.width, header.height));
  }
  if (header.channels < 1 || header.channels > 4 || (header.bit_depth != 8 && header.bit_depth != 16) ||
      header.row_bytes != size_t{header.width} * header.channels * (header.bit_depth / 8)) {
    return FileError(name, "unsupported PNG layout");
  }
  const uint64_t compressed = source.size - source.offset;
  if (header.filtered_bytes / kDeflateMaxRatio > compressed) {
    return FileError(name, "bad PNG: " + std::to_string(header.width) + " x " + std::to_string(header.height) +
                               " pixels need " + std::to_string(header.filtered_bytes) +
                               " bytes of image data, more than the " + std::to_string(compressed) +
                               " bytes left in the file can hold");
  }

  RowClassifier classifier(static_cast<int>(header.width), header.channels,
                           header.bit_depth == 8 ? 255u : 65535u, metadata);
  OccupancyMessage message;
  std::vector<unsigned char> buffer;
  std::vector<png_bytep> rows;
  try {
    message = EmptyMessage(static_cast<int>(header.width), static_cast<int>(header.height), metadata);
    buffer.resize(header.interlaced ? header.row_bytes * header.height : header.row_bytes);
    if (header.interlaced) rows.resize(header.height);
  } catch (const std::bad_alloc&) {
    return absl::ResourceExhaustedError(name + ": not enough memory to decode the PNG");
  }
  auto classify = [&](uint32_t file_row, const unsigned char* samples) {
    if (header.bit_depth == 8) {
      classifier.Classify(samples, RowOf(message, file_row));
    } else {
      classifier.ClassifyBigEndian16(samples, RowOf(message, file_row));
    }
  };
  if (header.interlaced) {
    for (uint32_t row = 0; row < header.height; ++row) rows[row] = buffer.data() + row * header.row_bytes;
    if (!ReadPngImage(png, rows.data())) return FileError(name, std::string("bad PNG: ") + error.message);
    for (uint32_t row = 0; row < header.height; ++row) classify(row, rows[row]);
  } else {
    const bool ok =
        ReadPngRowByRow(png, buffer.data(), header.height, [&](uint32_t row) { classify(row, buffer.data()); });
    if (!ok) return FileError(name, std::string("bad PNG: ") + error.message);
  }
  return message;
}

// ----------------------------------------------------------------------------
// YAML.

std::string Lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

absl::StatusOr<double> YamlNumber(const YAML::Node& node, const std::string& key, const std::string& name) {
  if (!node.IsScalar()) return FileError(name, "'" + key + "' must be a number");
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value)) {
    return FileError(name, "'" + key + "' is not a number: '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) return FileError(name, "'" + key + "' must be finite, got '" + node.Scalar() + "'");
  return value;
}

absl::StatusOr<double> RequiredYamlNumber(const YAML::Node& doc, const std::string& key, const std::string& name) {
  const YAML::Node node = doc[key];
  if (!node.IsDefined() || node.IsNull()) return FileError(name, "missing key '" + key + "'");
  return YamlNumber(node, key, name);
}

absl::StatusOr<RosMapMetadata> ParseRosMapYamlUnchecked(std::string_view text, const std::string& name) {
  const YAML::Node doc = YAML::Load(std::string(text));
  if (!doc.IsMap()) return FileError(name, "not a ROS map YAML file: the document is not a mapping of keys");
  RosMapMetadata metadata;

  const YAML::Node image = doc["image"];
  if (!image.IsDefined() || image.IsNull()) return FileError(name, "missing key 'image'");
  if (!image.IsScalar() || image.Scalar().empty()) return FileError(name, "'image' must be a file name");
  metadata.image = image.Scalar();

  RELAYPLAN_ASSIGN_OR_RETURN(metadata.resolution, RequiredYamlNumber(doc, "resolution", name));
  if (metadata.resolution <= 0.0) {
    return FileError(name, "'resolution' must be positive, got " + doc["resolution"].Scalar());
  }

  const YAML::Node origin = doc["origin"];
  if (!origin.IsDefined() || origin.IsNull()) return FileError(name, "missing key 'origin'");
  if (!origin.IsSequence() || origin.size() != 3) return FileError(name, "'origin' must be a list [x, y, yaw]");
  RELAYPLAN_ASSIGN_OR_RETURN(metadata.origin.x, YamlNumber(origin[0], "origin[0]", name));
  RELAYPLAN_ASSIGN_OR_RETURN(metadata.origin.y, YamlNumber(origin[1], "origin[1]", name));
  RELAYPLAN_ASSIGN_OR_RETURN(metadata.origin.yaw, YamlNumber(origin[2], "origin[2]", name));

  RELAYPLAN_ASSIGN_OR_RETURN(metadata.occupied_thresh, RequiredYamlNumber(doc, "occupied_thresh", name));
  RELAYPLAN_ASSIGN_OR_RETURN(metadata.free_thresh, RequiredYamlNumber(doc, "free_thresh", name));
  if (metadata.occupied_thresh < 0.0 || metadata.occupied_thresh > 1.0) {
    return FileError(name, "'occupied_thresh' must be in [0, 1], got " + doc["occupied_thresh"].Scalar());
  }
  if (metadata.free_thresh < 0.0 || metadata.free_thresh > 1.0) {
    return FileError(name, "'free_thresh' must be in [0, 1], got " + doc["free_thresh"].Scalar());
  }
  if (metadata.free_thresh >= metadata.occupied_thresh) {
    return FileError(name, "'free_thresh' (" + doc["free_thresh"].Scalar() + ") must be below 'occupied_thresh' (" +
                               doc["occupied_thresh"].Scalar() + ")");
  }

  const YAML::Node negate = doc["negate"];
  if (negate.IsDefined() && !negate.IsNull()) {
    if (!negate.IsScalar()) return FileError(name, "'negate' must be 0 or 1");
    int as_int = 0;
    bool as_bool = false;
    if (YAML::convert<int>::decode(negate, as_int)) {
      metadata.negate = as_int != 0;
    } else if (YAML::convert<bool>::decode(negate, as_bool)) {
      metadata.negate = as_bool;
    } else {
      return FileError(name, "'negate' must be 0 or 1, got '" + negate.Scalar() + "'");
    }
  }

  const YAML::Node mode = doc["mode"];
  if (mode.IsDefined() && !mode.IsNull()) {
    if (!mode.IsScalar()) return FileError(name, "'mode' must be trinary, scale or raw");
    const std::string value = Lowercase(mode.Scalar());
    if (value == "trinary") {
      metadata.mode = MapMode::kTrinary;
    } else if (value == "scale") {
      metadata.mode = MapMode::kScale;
    } else if (value == "raw") {
      metadata.mode = MapMode::kRaw;
    } else {
      return FileError(name, "'mode' must be trinary, scale or raw, got '" + mode.Scalar() + "'");
    }
  }
  return metadata;
}

bool HasPngSignature(std::string_view bytes) {
  return bytes.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) == 0;
}

std::string Extension(const std::string& path) {
  return Lowercase(std::filesystem::path(path).extension().string());
}

std::string FormatDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

// A YAML scalar for a file name: plain when it is safe, else double-quoted.
std::string YamlString(const std::string& text) {
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '/';
  });
  if (plain) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      quoted.push_back('\\');
      quoted.push_back(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escape[5];
      std::snprintf(escape, sizeof(escape), "\\x%02x", static_cast<unsigned char>(c));
      quoted += escape;
    } else {
      quoted.push_back(c);
    }
  }
  return quoted + "\"";
}

absl::Status WriteFile(const std::string& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return FileError(path, std::string("cannot open for writing: ") + std::strerror(errno));
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.close();
  if (!out) return FileError(path, "write error");
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<RosMapMetadata> ParseRosMapYamlText(std::string_view text, const std::string& name) {
  try {
    return ParseRosMapYamlUnchecked(text, name);
  } catch (const YAML::Exception& e) {
    return FileError(name, std::string("YAML syntax error: ") + e.what());
  } catch (const std::bad_alloc&) {
    return absl::ResourceExhaustedError(name + ": out of memory while parsing YAML");
  } catch (const std::exception& e) {
    return FileError(name, std::string("cannot parse YAML: ") + e.what());
  }
}

absl::StatusOr<RosMapMetadata> ParseRosMapYaml(const std::string& yaml_path) {
  RELAYPLAN_ASSIGN_OR_RETURN(const FileBytes text, ReadWholeFile(yaml_path));
  RELAYPLAN_ASSIGN_OR_RETURN(RosMapMetadata metadata, ParseRosMapYamlText(text.view(), yaml_path));
  const std::filesystem::path image(metadata.image);
  if (image.is_relative()) {
    metadata.image = (std::filesystem::path(yaml_path).parent_path() / image).string();
  }
  return metadata;
}

absl::StatusOr<OccupancyMessage> OccupancyFromImageBytes(std::string_view bytes, const RosMapMetadata& metadata,
                                                         const std::string& name) {
  if (!std::isfinite(metadata.resolution) || metadata.resolution <= 0.0) {
    return FileError(name, "resolution must be a positive number of metres");
  }
  if (metadata.mode != MapMode::kRaw &&
      !(metadata.free_thresh >= 0.0 && metadata.occupied_thresh <= 1.0 &&
        metadata.free_thresh < metadata.occupied_thresh)) {
    return FileError(name, "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1");
  }
  if (bytes.empty()) return FileError(name, "empty file");
  if (HasPngSignature(bytes)) return DecodePng(bytes, metadata, name);
  RELAYPLAN_ASSIGN_OR_RETURN(const DecodedImage image, DecodePgm(bytes, name));
  return MessageFromImage(image, metadata);
}

absl::StatusOr<OccupancyMessage> LoadRosMapImage(const std::string& image_path, const RosMapMetadata& metadata) {
  RELAYPLAN_ASSIGN_OR_RETURN(const FileBytes bytes, ReadWholeFile(image_path));
  return OccupancyFromImageBytes(bytes.view(), metadata, image_path);
}

absl::StatusOr<OccupancyMessage> LoadRosMap(const std::string& yaml_path, RosMapMetadata* metadata) {
  RELAYPLAN_ASSIGN_OR_RETURN(RosMapMetadata parsed, ParseRosMapYaml(yaml_path));
  absl::StatusOr<OccupancyMessage> message = LoadRosMapImage(parsed.image, parsed);
  if (!message.ok()) {
    return absl::Status(message.status().code(),
                        yaml_path + ": image " + std::string(message.status().message()));
  }
  if (metadata != nullptr) *metadata = std::move(parsed);
  return message;
}

absl::StatusOr<OccupancyMessage> ParseMovingAiMapText(std::string_view text, const std::string& name,
                                                      double resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    return FileError(name, "resolution must be a positive number of metres");
  }
  size_t position = 0;
  int line_number = 0;
  auto next_line = [&](std::string_view& line) {
    if (position >= text.size()) return false;
    size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    line = text.substr(position, end - position);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    position = end + 1;
    ++line_number;
    return true;
  };
  auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };

  std::string_view line;
  if (!next_line(line) || trim(line).substr(0, 4) != "type") {
    return FileError(name, "not a MovingAI map: the first line must be 'type <name>'");
  }
  int64_t width = -1, height = -1;
  bool saw_map = false;
  while (next_line(line)) {
    const std::string_view header = trim(line);
    if (header.empty()) continue;
    if (header == "map") {
      saw_map = true;
      break;
    }
    const size_t space = header.find_first_of(" \t");
    const std::string_view key = header.substr(0, space);
    if (key != "height" && key != "width") {
      return FileError(name, "line " + std::to_string(line_number) + ": unexpected header '" + std::string(header) + "'");
    }
    const std::string_view value_text = space == std::string_view::npos ? std::string_view() : trim(header.substr(space));
    int64_t value = 0;
    const auto [end, error] = std::from_chars(value_text.data(), value_text.data() + value_text.size(), value);
    if (value_text.empty() || error != std::errc() || end != value_text.data() + value_text.size()) {
      return FileError(name, "line " + std::to_string(line_number) + ": '" + std::string(key) +
                                 "' is not a number: '" + std::string(value_text) + "'");
    }
    if (value < 1 || value > kMaxGridCells) {
      return FileError(name, "'" + std::string(key) + "' must be between 1 and " + std::to_string(kMaxGridCells) +
                                 ", got " + std::to_string(value));
    }
    (key == "height" ? height : width) = value;
  }
  if (height < 0) return FileError(name, "missing 'height' header line");
  if (width < 0) return FileError(name, "missing 'width' header line");
  if (!saw_map) return FileError(name, "truncated: missing the 'map' line");
  if (width * height > kMaxGridCells) return FileError(name, DimensionsLimitReason(width, height));
  if (static_cast<uint64_t>(width * height) > text.size() - std::min(position, text.size())) {
    return FileError(name, "truncated: " + std::to_string(width) + " x " + std::to_string(height) +
                               " cells do not fit in the rest of the file");
  }

  OccupancyMessage message;
  message.width = static_cast<int>(width);
  message.height = static_cast<int>(height);
  message.resolution = resolution_m;
  message.data.resize(static_cast<size_t>(width * height));
  for (int64_t row = 0; row < height; ++row) {
    if (!next_line(line)) {
      return FileError(name, "truncated: found " + std::to_string(row) + " map rows, expected " + std::to_string(height));
    }
    if (static_cast<int64_t>(line.size()) != width) {
      return FileError(name, "map row " + std::to_string(row) + " (line " + std::to_string(line_number) + ") has " +
                                 std::to_string(line.size()) + " characters, expected " + std::to_string(width));
    }
    int8_t* out = message.data.data() + (height - 1 - row) * width;
    for (int64_t column = 0; column < width; ++column) {
      switch (line[column]) {
        case '.':
        case 'G':
        case 'S':
          out[column] = 0;
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          out[column] = 100;
          break;
        default:
          return FileError(name, "map row " + std::to_string(row) + " column " + std::to_string(column) +
                                     ": unexpected character '" + std::string(1, line[column]) + "'");
      }
    }
  }
  while (next_line(line)) {
    if (!trim(line).empty()) {
      return FileError(name, "line " + std::to_string(line_number) + ": more map rows than height " +
                                 std::to_string(height));
    }
  }
  return message;
}

absl::StatusOr<OccupancyMessage> LoadMovingAiMap(const std::string& path, double resolution_m) {
  RELAYPLAN_ASSIGN_OR_RETURN(const FileBytes text, ReadWholeFile(path));
  return ParseMovingAiMapText(text.view(), path, resolution_m);
}

absl::StatusOr<OccupancyMessage> LoadMapFile(const std::string& path, const MapLoadOptions& options) {
  const std::string extension = Extension(path);
  if (extension == ".yaml" || extension == ".yml") return LoadRosMap(path);
  if (extension == ".map") return LoadMovingAiMap(path, options.resolution_m);
  if (extension == ".pgm" || extension == ".png") {
    RosMapMetadata metadata;
    metadata.image = path;
    metadata.resolution = options.resolution_m;
    return LoadRosMapImage(path, metadata);
  }
  return FileError(path, "unknown map format '" + extension + "': expected .yaml/.yml (ROS), .map (MovingAI), "
                                                              ".pgm or .png");
}

absl::Status WriteRosMap(const OccupancyMessage& message, const std::string& yaml_path) {
  if (message.width < 1 || message.height < 1 ||
      int64_t{message.width} * message.height > kMaxGridCells ||
      static_cast<int64_t>(message.data.size()) != int64_t{message.width} * message.height) {
    return absl::InvalidArgumentError("cannot write a map whose size is " + std::to_string(message.width) + " x " +
                                      std::to_string(message.height) + " with " +
                                      std::to_string(message.data.size()) + " values");
  }
  if (!std::isfinite(message.resolution) || message.resolution <= 0.0 || !std::isfinite(message.origin.x) ||
      !std::isfinite(message.origin.y) || !std::isfinite(message.origin.yaw)) {
    return absl::InvalidArgumentError("cannot write a map without a positive resolution and a finite origin");
  }
  bool trinary_only = true;
  for (const int8_t value : message.data) {
    if (value < -1 || value > 100) {
      return absl::InvalidArgumentError("cannot write occupancy value " + std::to_string(value));
    }
    if (value != -1 && value != 0 && value != 100) trinary_only = false;
  }
  const std::filesystem::path yaml(yaml_path);
  if (!yaml.has_stem() || yaml.filename() == "." || yaml.filename() == "..") {
    return absl::InvalidArgumentError(yaml_path + ": not a file name for the map's YAML");
  }
  const std::string image_name = yaml.stem().string() + ".pgm";
  const std::string image_path = (yaml.parent_path() / image_name).string();

  std::string pgm = "P5\n# CREATOR: relayplan WriteRosMap\n" + std::to_string(message.width) + " " +
                    std::to_string(message.height) + "\n255\n";
  const size_t header_size = pgm.size();
  const size_t width = static_cast<size_t>(message.width);
  pgm.resize(header_size + message.data.size());
  for (int row = 0; row < message.height; ++row) {
    const int8_t* in = message.data.data() + (message.height - 1 - row) * width;
    char* out = pgm.data() + header_size + row * width;
    for (size_t i = 0; i < width; ++i) {
      const int value = in[i];
      unsigned char pixel;
      if (trinary_only) {
        pixel = value == 0 ? 254 : value == 100 ? 0 : 205;
      } else {
        pixel = value < 0 ? 255 : static_cast<unsigned char>(value);
      }
      out[i] = static_cast<char>(pixel);
    }
  }
  std::string text = "image: " + YamlString(image_name) + "\n";
  text += std::string("mode: ") + (trinary_only ? "trinary" : "raw") + "\n";
  text += "resolution: " + FormatDouble(message.resolution) + "\n";
  text += "origin: [" + FormatDouble(message.origin.x) + ", " + FormatDouble(message.origin.y) + ", " +
          FormatDouble(message.origin.yaw) + "]\n";
  text += "negate: 0\n";
  text += "occupied_thresh: " + FormatDouble(kDefaultOccupiedThresh) + "\n";
  text += "free_thresh: " + FormatDouble(kDefaultFreeThresh) + "\n";
  RELAYPLAN_RETURN_IF_ERROR(WriteFile(image_path, pgm));
  return WriteFile(yaml_path, text);
}

}  // namespace relayplan
