// MCAP chunks uncompressed and checked (mcap_chunk.hpp; docs/bags.md, "MCAP").
#include "mcap_chunk.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <new>

#include "gyronoise/core/text.hpp"
#include "input_text.hpp"

namespace gyronoise::io::mcap {
namespace {

// The most a compressed byte can expand to, so that a chunk claiming a larger
// uncompressed_size is refused before anything is allocated (docs/bags.md, "MCAP"):
// zstd's densest block is an RLE block, 3 header bytes and 1 byte for at most 128 KiB
// (32768 per byte); an LZ4 sequence adds at most 255 bytes of match per extra byte.
constexpr std::uint64_t kZstdMaxRatio = 32768;
constexpr std::uint64_t kLz4MaxRatio = 256;
// Frame headers and end marks, which a tiny chunk holds besides its blocks.
constexpr std::uint64_t kFrameOverhead = 64;

std::string count_text(std::uint64_t bytes) { return std::to_string(bytes) + " bytes"; }

}  // namespace

struct ChunkInflater::Contexts {
  ZSTD_DCtx* zstd = nullptr;
  LZ4F_dctx* lz4 = nullptr;
  ~Contexts() {
    ZSTD_freeDCtx(zstd);
    if (lz4 != nullptr) LZ4F_freeDecompressionContext(lz4);
  }
};

ChunkInflater::ChunkInflater(std::string source)
    : source_(std::move(source)), contexts_(std::make_unique<Contexts>()) {}

ChunkInflater::~ChunkInflater() = default;

ChunkInflater::Records ChunkInflater::records(const ChunkRecord& chunk) {
  const Records compressed{chunk.records, chunk.records_size};
  Records out = compressed;
  if (chunk.compression.empty()) {
    if (chunk.uncompressed_size != chunk.records_size)
      throw RecordProblem{"an uncompressed chunk of " + count_text(chunk.records_size) +
                          " says its records hold " + count_text(chunk.uncompressed_size)};
  } else if (chunk.compression == "zstd") {
    unsigned char* dest = buffer_for(chunk, kZstdMaxRatio);
    inflate_zstd(chunk, dest);
    out = {dest, static_cast<std::size_t>(chunk.uncompressed_size)};
  } else if (chunk.compression == "lz4") {
    unsigned char* dest = buffer_for(chunk, kLz4MaxRatio);
    inflate_lz4(chunk, dest);
    out = {dest, static_cast<std::size_t>(chunk.uncompressed_size)};
  } else {
    throw RecordProblem{"chunk compression '" + text::shown(chunk.compression) +
                        "' is not supported (MCAP's are none, zstd and lz4)"};
  }
  // CRC-32 (zlib's, the one MCAP specifies) of the uncompressed records; 0 = not given.
  if (chunk.uncompressed_crc != 0) {
    const auto crc = static_cast<std::uint32_t>(crc32_z(0, out.data, out.size));
    if (crc != chunk.uncompressed_crc)
      throw RecordProblem{"CRC mismatch in the chunk's records: the record says " +
                          std::to_string(chunk.uncompressed_crc) + ", its " +
                          count_text(out.size) + " give " + std::to_string(crc) +
                          " (the file is corrupt)"};
  }
  return out;
}

unsigned char* ChunkInflater::buffer_for(const ChunkRecord& chunk, std::uint64_t max_ratio) {
  const std::uint64_t claimed = chunk.uncompressed_size;
  // Divided, not multiplied: the claim comes from the file and may be near 2^64.
  if (claimed / max_ratio > chunk.records_size + kFrameOverhead)
    throw RecordProblem{"a " + chunk.compression + " chunk of " + count_text(chunk.records_size) +
                        " claims " + count_text(claimed) + " uncompressed, more than " +
                        chunk.compression + " can expand to"};
  if (claimed > buffer_.size()) {
    detail::check_memory_for(static_cast<std::size_t>(claimed), "the chunk's uncompressed records",
                             source_);
    buffer_.resize(static_cast<std::size_t>(claimed));
  }
  // One byte at least, so that even an empty chunk decompresses into a real pointer.
  if (buffer_.empty()) buffer_.resize(1);
  return buffer_.data();
}

void ChunkInflater::inflate_zstd(const ChunkRecord& chunk, unsigned char* out) {
  if (contexts_->zstd == nullptr) contexts_->zstd = ZSTD_createDCtx();
  if (contexts_->zstd == nullptr) throw std::bad_alloc();
  const std::size_t expected = static_cast<std::size_t>(chunk.uncompressed_size);
  const std::size_t got =
      ZSTD_decompressDCtx(contexts_->zstd, out, expected, chunk.records, chunk.records_size);
  if (ZSTD_isError(got) != 0)
    throw RecordProblem{std::string("the zstd chunk does not decompress: ") + ZSTD_getErrorName(got) +
                        " (uncompressed_size " + std::to_string(expected) + ")"};
  if (got != expected)
    throw RecordProblem{"the zstd chunk decompresses to " + count_text(got) +
                        ", its uncompressed_size says " + count_text(expected)};
}

// The LZ4 frame format (one or more frames back to back): LZ4F_decompress is called
// until the input is used up; it reports 0 at each frame's end.
void ChunkInflater::inflate_lz4(const ChunkRecord& chunk, unsigned char* out) {
  if (contexts_->lz4 == nullptr &&
      LZ4F_isError(LZ4F_createDecompressionContext(&contexts_->lz4, LZ4F_VERSION)) != 0)
    throw std::bad_alloc();
  LZ4F_dctx* context = contexts_->lz4;
  LZ4F_resetDecompressionContext(context);
  const std::size_t expected = static_cast<std::size_t>(chunk.uncompressed_size);
  std::size_t in = 0, made = 0, hint = 1;
  while (in < chunk.records_size) {
    std::size_t out_room = expected - made;
    std::size_t in_left = chunk.records_size - in;
    hint = LZ4F_decompress(context, out + made, &out_room, chunk.records + in, &in_left, nullptr);
    if (LZ4F_isError(hint) != 0)
      throw RecordProblem{std::string("the lz4 chunk does not decompress: ") + LZ4F_getErrorName(hint)};
    if (out_room == 0 && in_left == 0 && hint != 0)
      throw RecordProblem{"the lz4 chunk decompresses to more than its uncompressed_size, " +
                          count_text(expected)};
    in += in_left;
    made += out_room;
  }
  if (hint != 0)
    throw RecordProblem{"the lz4 chunk ends inside a frame (" + count_text(made) + " of " +
                        count_text(expected) + " decompressed): it is truncated or corrupt"};
  if (made != expected)
    throw RecordProblem{"the lz4 chunk decompresses to " + count_text(made) +
                        ", its uncompressed_size says " + count_text(expected)};
}

}  // namespace gyronoise::io::mcap
