#pragma once
// The records of an MCAP Chunk, uncompressed (docs/bags.md, "MCAP"): none, zstd (one or
// more zstd frames) or lz4 (the LZ4 *frame* format, as the MCAP libraries write it),
// their size checked against the record's uncompressed_size and their CRC-32 against
// uncompressed_crc when that is not 0. Internal to bag_mcap.cpp.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "mcap_records.hpp"

namespace gyronoise::io::mcap {

/// Uncompresses chunk after chunk into one buffer that grows to the largest chunk.
/// Throws RecordProblem for an unknown compression, a size the compressed bytes cannot
/// expand to, a decompression failure or a CRC mismatch; InputError (naming `source`)
/// when the memory for the uncompressed records is not there.
class ChunkInflater {
 public:
  explicit ChunkInflater(std::string source);
  ~ChunkInflater();
  ChunkInflater(const ChunkInflater&) = delete;
  ChunkInflater& operator=(const ChunkInflater&) = delete;

  struct Records {
    const unsigned char* data;
    std::size_t size;
  };
  /// The chunk's uncompressed records: in place when uncompressed, else in the buffer
  /// (valid until the next call).
  Records records(const ChunkRecord& chunk);

 private:
  unsigned char* buffer_for(const ChunkRecord& chunk, std::uint64_t max_ratio);
  void inflate_zstd(const ChunkRecord& chunk, unsigned char* out);
  void inflate_lz4(const ChunkRecord& chunk, unsigned char* out);

  std::string source_;
  std::vector<unsigned char> buffer_;
  struct Contexts;
  std::unique_ptr<Contexts> contexts_;
};

}  // namespace gyronoise::io::mcap
