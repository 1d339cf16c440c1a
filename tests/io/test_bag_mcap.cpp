// The MCAP reader (io/src/bag_mcap.cpp; docs/bags.md, "MCAP") against files written by
// tests/io/mcap_writer.hpp: values and times back to the last bit for every layout
// and compression, the topic list with and without a summary, and malformed files
// (truncated anywhere, corrupt chunks, CRC mismatches, wrong schema, empty topic),
// each an InputError naming the file and the place.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bag_formats.hpp"
#include "gyronoise/core/error.hpp"
#include "io/mcap_writer.hpp"

namespace gyronoise::io {
namespace {

namespace mw = test::mcap;
using ::testing::HasSubstr;

constexpr std::string_view kImu = "sensor_msgs/msg/Imu";

/// Scratch files live in memory where there is a tmpfs: the truncation tests rewrite one
/// file thousands of times, and a disk's discards on each rewrite take seconds.
std::filesystem::path scratch_directory() {
  std::error_code error;
  if (std::filesystem::is_directory("/dev/shm", error) && ::access("/dev/shm", W_OK) == 0)
    return "/dev/shm";
  return std::filesystem::temp_directory_path();
}

/// A scratch file per test, removed at the end.
class McapFile {
 public:
  explicit McapFile(const std::string& tag)
      : path_((scratch_directory() /
               ("gyronoise_mcap_" + tag + "_" + std::to_string(::getpid()) + ".mcap"))
                  .string()) {}
  ~McapFile() { std::filesystem::remove(path_); }
  const std::string& write(const mw::Bytes& bytes) const {
    mw::write_file(path_, bytes);
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Samples with arbitrary bit patterns (any finite double, both signs, tiny and huge),
/// so that "to the last bit" means something; stamps and log times distinct.
std::vector<mw::ImuSample> samples(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 bits(seed);  // raw engine output: the same on every platform
  std::vector<mw::ImuSample> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    mw::ImuSample& s = out[i];
    s.log_time_ns = 1'700'000'000'000'000'000ULL + i * 5'000'000ULL + (bits() % 1000);
    s.stamp_sec = static_cast<std::int32_t>(1'700'000'000 + i / 200);
    s.stamp_nanosec = static_cast<std::uint32_t>((i % 200) * 5'000'000 + bits() % 1000);
    for (double& v : s.values) {
      double x = 0.0;
      do x = std::bit_cast<double>(bits());
      while (!std::isfinite(x));
      v = x;
    }
  }
  return out;
}

std::vector<ImuMessage> read_all(const std::string& path, const std::string& topic) {
  std::vector<ImuMessage> got;
  bags::read_mcap_imu(path, topic, [&](const ImuMessage& m) { got.push_back(m); });
  return got;
}

void expect_same(const std::vector<mw::ImuSample>& written, const std::vector<ImuMessage>& got) {
  ASSERT_EQ(got.size(), written.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].index, i);
    EXPECT_EQ(got[i].receive_time_ns, static_cast<std::int64_t>(written[i].log_time_ns));
    EXPECT_EQ(got[i].header_stamp_ns,
              std::int64_t{written[i].stamp_sec} * 1'000'000'000 + written[i].stamp_nanosec);
    for (std::size_t k = 0; k < kImuAxes; ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(got[i].values[k]),
                std::bit_cast<std::uint64_t>(written[i].values[k]))
          << "message " << i << " axis " << k;
  }
}

/// A file with an Imu topic "/imu" (and a String topic "/chatter" interleaved).
struct Layout {
  const char* name;
  mw::WriterOptions options;
};

mw::Bytes imu_file(const mw::WriterOptions& options, const std::vector<mw::ImuSample>& data,
                   bool with_chatter = true) {
  mw::Writer writer(options);
  const std::uint16_t imu_schema = writer.add_schema(kImu);
  const std::uint16_t imu = writer.add_channel(imu_schema, "/imu");
  std::uint16_t chatter = 0;
  if (with_chatter)
    chatter = writer.add_channel(writer.add_schema("std_msgs/msg/String", "ros2msg", "string data\n"),
                                 "/chatter");
  for (std::size_t i = 0; i < data.size(); ++i) {
    writer.add_imu(imu, data[i]);
    if (with_chatter && i % 7 == 3) writer.add_message(chatter, data[i].log_time_ns, {0, 1, 0, 0, 1, 0, 0, 0, 0});
  }
  if (with_chatter) writer.add_attachment_and_metadata();
  return writer.finish();
}

class McapLayouts : public ::testing::TestWithParam<Layout> {};

TEST_P(McapLayouts, ValuesAndTimesComeBackToTheLastBit) {
  const auto data = samples(1000, 13);
  McapFile file(GetParam().name);
  const auto got = read_all(file.write(imu_file(GetParam().options, data)), "/imu");
  expect_same(data, got);
}

TEST_P(McapLayouts, TopicsListTheImuChannelsOnly) {
  const auto data = samples(250, 5);
  McapFile file(std::string(GetParam().name) + "_topics");
  const auto topics = bags::mcap_imu_topics(file.write(imu_file(GetParam().options, data)));
  ASSERT_EQ(topics.size(), 1u);
  EXPECT_EQ(topics[0].name, "/imu");
  EXPECT_EQ(topics[0].type, kImu);
  EXPECT_EQ(topics[0].message_count, 250u);
}

mw::WriterOptions layout(bool chunked, mw::Compression compression, bool summary = false,
                         bool crcs = true) {
  return {.chunked = chunked, .compression = compression, .messages_per_chunk = 64, .crcs = crcs,
          .message_index = true, .summary = summary};
}

INSTANTIATE_TEST_SUITE_P(
    McapReader, McapLayouts,
    ::testing::Values(Layout{"unchunked", layout(false, mw::Compression::none)},
                      Layout{"chunked", layout(true, mw::Compression::none)},
                      Layout{"zstd", layout(true, mw::Compression::zstd)},
                      Layout{"lz4", layout(true, mw::Compression::lz4)},
                      Layout{"zstd_summary", layout(true, mw::Compression::zstd, true)},
                      Layout{"lz4_no_crcs", layout(true, mw::Compression::lz4, true, false)},
                      Layout{"unchunked_summary", layout(false, mw::Compression::none, true)}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(McapReader, TopicsOfTwoImuChannelsAndOneOtherInNameOrder) {
  for (const bool summary : {false, true}) {
    mw::Writer writer(layout(true, mw::Compression::zstd, summary));
    const auto imu = writer.add_schema(kImu);
    const auto b = writer.add_channel(imu, "/imu_b");
    const auto a = writer.add_channel(imu, "/imu_a");
    // A second publisher on /imu_a: its messages count for the same topic.
    const auto a2 = writer.add_channel(imu, "/imu_a");
    const auto odometry = writer.add_channel(writer.add_schema("nav_msgs/msg/Odometry"), "/odom");
    const auto data = samples(30, 1);
    for (std::size_t i = 0; i < data.size(); ++i) writer.add_imu(i % 3 == 0 ? b : i % 3 == 1 ? a : a2, data[i]);
    writer.add_message(odometry, 1, {0, 1, 0, 0});
    McapFile file(summary ? "two_summary" : "two");
    const auto topics = bags::mcap_imu_topics(file.write(writer.finish()));
    ASSERT_EQ(topics.size(), 2u) << "summary " << summary;
    EXPECT_EQ(topics[0].name, "/imu_a");
    EXPECT_EQ(topics[0].message_count, 20u);
    EXPECT_EQ(topics[1].name, "/imu_b");
    EXPECT_EQ(topics[1].message_count, 10u);
    // Reading /imu_a gives both publishers' messages, in file order, indexed 0..19.
    const auto got = read_all(file.path(), "/imu_a");
    ASSERT_EQ(got.size(), 20u);
    EXPECT_EQ(got[19].index, 19u);
    EXPECT_EQ(got[0].receive_time_ns, static_cast<std::int64_t>(data[1].log_time_ns));
  }
}

TEST(McapReader, UnknownOpcodesAreSkipped) {
  const auto data = samples(20, 2);
  mw::Writer writer(layout(true, mw::Compression::lz4));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
  for (std::size_t i = 0; i < 10; ++i) writer.add_imu(imu, data[i]);
  writer.add_raw_record(0x80, {1, 2, 3});  // an application extension
  writer.add_raw_record(0x0D, {});         // a MetadataIndex in the data section, empty
  for (std::size_t i = 10; i < 20; ++i) writer.add_imu(imu, data[i]);
  McapFile file("opcodes");
  expect_same(data, read_all(file.write(writer.finish()), "/imu"));
}

// ---- malformed files: InputError naming the file and the place ----

/// The InputError's message when reading `topic` of `bytes`; fails the test otherwise.
std::string read_error(const mw::Bytes& bytes, const std::string& topic = "/imu",
                       const std::string& tag = "bad") {
  McapFile file(tag);
  try {
    read_all(file.write(bytes), topic);
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr(file.path()));
    return message;
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

void put_u64_at(mw::Bytes& bytes, std::size_t at, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) bytes[at + i] = static_cast<unsigned char>(value >> (8 * i));
}

TEST(McapReader, TruncatedAnywhereIsAnInputError) {
  // A file cut short no longer ends with the magic: refused before the walk, whatever
  // the cut. Every 7th cut point and the last 64 (the Footer and the magic): never a
  // crash, never another exception, always an InputError naming the file.
  const auto full = imu_file(layout(true, mw::Compression::zstd, true), samples(6, 3));
  McapFile file("cut");
  for (std::size_t cut = 0; cut < full.size(); cut += cut + 64 < full.size() ? 7 : 1) {
    file.write(mw::Bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut)));
    EXPECT_THROW(read_all(file.path(), "/imu"), InputError) << "cut at " << cut;
    EXPECT_THROW(bags::mcap_imu_topics(file.path()), InputError) << "cut at " << cut;
  }
}

TEST(McapReader, TruncatedAnywhereWithTheEndMagicPutBackIsAnInputError) {
  // The cuts with the 8 end-magic bytes appended again, so that the walk itself meets
  // the cut: every record length and field is checked. Every cut point of a file with
  // every kind of record (uncompressed), every third one of the compressed files; the
  // topic list (the same walk, or the summary) at every fifth. Under ASan the file
  // writes and mappings dominate: this keeps the test within seconds there.
  for (const auto compression : {mw::Compression::none, mw::Compression::zstd, mw::Compression::lz4}) {
    const auto full = imu_file(layout(true, compression, true), samples(6, 3));
    const std::size_t step = compression == mw::Compression::none ? 1 : 3;
    McapFile file("cut_magic");
    for (std::size_t cut = 8; cut + 8 < full.size(); cut += step) {
      mw::Bytes cut_file(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
      cut_file.insert(cut_file.end(), mw::Writer::kMagic.begin(), mw::Writer::kMagic.end());
      file.write(cut_file);
      EXPECT_THROW(read_all(file.path(), "/imu"), InputError) << "cut at " << cut;
      if (cut % 5 == 0) {
        EXPECT_THROW(bags::mcap_imu_topics(file.path()), InputError) << "cut at " << cut;
      }
    }
  }
}

TEST(McapReader, CutAtTheEndIsNamedTruncated) {
  auto bytes = imu_file(layout(true, mw::Compression::zstd), samples(12, 3));
  bytes.resize(bytes.size() - 100);
  EXPECT_THAT(read_error(bytes), HasSubstr("truncated"));
}

TEST(McapReader, ARecordLengthPastTheEndIsNamed) {
  const auto data = samples(12, 3);
  mw::Writer writer(layout(true, mw::Compression::none));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
  for (const auto& s : data) writer.add_imu(imu, s);
  auto bytes = writer.finish();
  const std::size_t chunk = writer.chunk_offsets().at(0);
  put_u64_at(bytes, chunk + 1, 0x7fff'ffff'ffff'ff00ULL);  // the Chunk record's length
  const std::string message = read_error(bytes);
  EXPECT_THAT(message, HasSubstr("Chunk record at byte " + std::to_string(chunk)));
  EXPECT_THAT(message, HasSubstr("runs past the end of the file"));
}

TEST(McapReader, AFlippedByteInAChunkIsACrcMismatch) {
  for (const auto compression : {mw::Compression::none, mw::Compression::zstd, mw::Compression::lz4}) {
    mw::Writer writer(layout(true, compression));
    const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
    for (const auto& s : samples(200, 4)) writer.add_imu(imu, s);
    auto bytes = writer.finish();
    const std::size_t chunk = writer.chunk_offsets().at(1);
    // A byte in the middle of the second chunk's records: with no compression it lands
    // in a double, which only the CRC can notice; compressed, decompression may notice
    // first. Either way the chunk is named.
    const std::size_t middle = writer.chunk_records_offsets().at(1) + writer.chunk_records_sizes().at(1) / 2;
    bytes[middle] ^= 0x10;
    const std::string message = read_error(bytes);
    EXPECT_THAT(message, HasSubstr("Chunk record at byte " + std::to_string(chunk)));
    if (compression == mw::Compression::none) {
      EXPECT_THAT(message, HasSubstr("CRC mismatch in the chunk"));
    }
  }
}

TEST(McapReader, AFlippedByteInTheDataSectionIsACrcMismatch) {
  mw::Writer writer(layout(false, mw::Compression::none));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
  for (const auto& s : samples(20, 4)) writer.add_imu(imu, s);
  auto bytes = writer.finish();
  // The last byte before DataEnd (13 bytes) and the Footer (29) and magic (8): the top
  // byte of the last message's last covariance, which nothing but the CRC checks.
  bytes[bytes.size() - 8 - 29 - 13 - 1] ^= 0x01;
  EXPECT_THAT(read_error(bytes), HasSubstr("CRC mismatch in the data section"));
}

/// The file offsets of the top-level records with this opcode (an unchunked file's
/// messages), found by walking the record prefixes after the leading magic.
std::vector<std::size_t> top_level_records(const mw::Bytes& bytes, std::uint8_t opcode) {
  std::vector<std::size_t> found;
  std::size_t pos = 8;
  while (pos + 9 <= bytes.size() - 8) {
    std::uint64_t length = 0;
    std::memcpy(&length, bytes.data() + pos + 1, 8);  // little-endian, as the test machines
    if (bytes[pos] == opcode) found.push_back(pos);
    if (bytes[pos] == 0x02) break;  // the Footer
    pos += 9 + static_cast<std::size_t>(length);
  }
  return found;
}

// The reader gives the pages it has walked back every 4 MiB (bag_mcap.cpp, McapBytes) and
// takes the data section's CRC as it goes: 60000 messages (about 20 MB, five releases and
// more) must still come back to the last bit, chunked or not.
TEST(McapReader, ALargeFileReadPastItsReleasedPagesComesBackToTheLastBit) {
  const auto data = samples(60000, 21);
  for (const bool chunked : {false, true}) {
    McapFile file(chunked ? "large_chunked" : "large_unchunked");
    const auto bytes = imu_file(layout(chunked, mw::Compression::none), data);
    ASSERT_GT(bytes.size(), std::size_t{16} << 20);
    expect_same(data, read_all(file.write(bytes), "/imu"));
  }
}

// A pipe's bytes are read into memory (bag_mcap.cpp, McapBytes), and memory that is not
// a file mapping is never released: MADV_DONTNEED would zero it, so a 20 MB file read
// through a FIFO (five release steps) would come back as zeros or fail its CRCs.
TEST(McapReader, ALargeFileThroughAPipeComesBackToTheLastBit) {
  const auto data = samples(60000, 23);
  const auto bytes = imu_file(layout(true, mw::Compression::none), data);
  ASSERT_GT(bytes.size(), std::size_t{16} << 20);
  McapFile fifo("fifo");
  ASSERT_EQ(::mkfifo(fifo.path().c_str(), 0600), 0);
  std::thread writer([&] { mw::write_file(fifo.path(), bytes); });  // blocks until the reader opens
  std::vector<ImuMessage> got;
  try {
    got = read_all(fifo.path(), "/imu");
  } catch (...) {
    writer.join();
    throw;
  }
  writer.join();
  expect_same(data, got);
}

// The data-section CRC is taken as the walk goes, over pages released long before
// DataEnd: a byte flipped in the 100th message of a 20 MB file (its last covariance's
// top byte, which nothing but the CRC checks) must still be found at DataEnd.
TEST(McapReader, AFlippedByteEarlyInALargeFileIsADataSectionCrcMismatch) {
  mw::Writer writer(layout(false, mw::Compression::none));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
  for (const auto& s : samples(60000, 22)) writer.add_imu(imu, s);
  auto bytes = writer.finish();
  ASSERT_GT(bytes.size(), std::size_t{16} << 20);
  const auto messages = top_level_records(bytes, 0x05);
  ASSERT_EQ(messages.size(), 60000u);
  std::uint64_t length = 0;
  std::memcpy(&length, bytes.data() + messages.at(99) + 1, 8);
  const std::size_t last_byte_of_100th = messages.at(99) + 9 + static_cast<std::size_t>(length) - 1;
  ASSERT_LT(last_byte_of_100th, std::size_t{1} << 20);  // within the first MiB: released by DataEnd
  bytes[last_byte_of_100th] ^= 0x01;
  const std::string message = read_error(bytes);
  EXPECT_THAT(message, HasSubstr("CRC mismatch in the data section"));
  EXPECT_THAT(message, HasSubstr("DataEnd record"));
}

TEST(McapReader, AFlippedByteInTheSummaryIsACrcMismatch) {
  auto bytes = imu_file(layout(true, mw::Compression::none, true), samples(20, 4), false);
  bytes[bytes.size() - 8 - 29 - 5] ^= 0x01;  // in the Statistics record, before the Footer
  McapFile file("summary");
  try {
    bags::mcap_imu_topics(file.write(bytes));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("CRC mismatch in the summary section"));
  }
}

TEST(McapReader, AnUnknownCompressionIsNamed) {
  auto bytes = imu_file(layout(true, mw::Compression::zstd), samples(20, 4));
  const std::string name = "zstd";
  auto at = std::search(bytes.begin(), bytes.end(), name.begin(), name.end());
  ASSERT_NE(at, bytes.end());
  at[3] = 'x';  // "zstx"
  const std::string message = read_error(bytes);
  EXPECT_THAT(message, HasSubstr("compression 'zstx' is not supported"));
  EXPECT_THAT(message, HasSubstr("Chunk record at byte"));
}

TEST(McapReader, AnImpossibleUncompressedSizeIsRefusedBeforeAllocating) {
  mw::Writer writer(layout(true, mw::Compression::zstd));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
  for (const auto& s : samples(20, 4)) writer.add_imu(imu, s);
  auto bytes = writer.finish();
  put_u64_at(bytes, writer.chunk_offsets().at(0) + 9 + 16, 1ULL << 60);  // uncompressed_size
  EXPECT_THAT(read_error(bytes), HasSubstr("more than zstd can expand to"));
}

TEST(McapReader, ATopicOfAnotherSchemaIsRefusedNamingIt) {
  mw::Writer writer(layout(true, mw::Compression::lz4));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
  const auto odometry = writer.add_channel(writer.add_schema("nav_msgs/msg/Odometry"), "/odom");
  for (const auto& s : samples(5, 4)) writer.add_imu(imu, s);
  writer.add_message(odometry, 1, {0, 1, 0, 0});
  const auto bytes = writer.finish();
  const std::string message = read_error(bytes, "/odom");
  EXPECT_THAT(message, HasSubstr("topic /odom"));
  EXPECT_THAT(message, HasSubstr("'nav_msgs/msg/Odometry'"));
  EXPECT_THAT(message, HasSubstr("not sensor_msgs/msg/Imu"));
}

TEST(McapReader, AnImuSchemaWithAnotherMessageEncodingIsRefused) {
  mw::Writer writer(layout(false, mw::Compression::none));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu", "json");
  writer.add_message(imu, 1, {'{', '}'});
  EXPECT_THAT(read_error(writer.finish()), HasSubstr("message encoding is 'json', not cdr"));
}

TEST(McapReader, AnEmptyTopicIsRefused) {
  mw::Writer writer(layout(true, mw::Compression::zstd));
  const auto schema = writer.add_schema(kImu);
  writer.add_channel(schema, "/imu");
  const auto other = writer.add_channel(schema, "/imu_other");
  for (const auto& s : samples(5, 4)) writer.add_imu(other, s);
  const std::string message = read_error(writer.finish());
  EXPECT_THAT(message, HasSubstr("'topic /imu': the topic has no messages"));
}

TEST(McapReader, AnUnknownTopicListsTheImuTopics) {
  const std::string message = read_error(imu_file(layout(true, mw::Compression::none), samples(5, 4)), "/nope");
  EXPECT_THAT(message, HasSubstr("no channel of the file has this topic"));
  EXPECT_THAT(message, HasSubstr("'/imu'"));
}

TEST(McapReader, AMessageOnAnUndefinedChannelIsNamed) {
  mw::Writer writer(layout(false, mw::Compression::none));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
  const auto data = samples(3, 4);
  writer.add_imu(imu, data[0]);
  writer.add_message(42, 7, mw::imu_cdr(data[1]));
  EXPECT_THAT(read_error(writer.finish()), HasSubstr("a message on channel 42, which no earlier Channel"));
}

TEST(McapReader, AMessageThatDoesNotDecodeNamesTopicAndIndex) {
  mw::Writer writer(layout(true, mw::Compression::lz4));
  const auto imu = writer.add_channel(writer.add_schema(kImu), "/imu");
  const auto data = samples(5, 4);
  for (std::size_t i = 0; i < 3; ++i) writer.add_imu(imu, data[i]);
  writer.add_message(imu, 9, {0x00, 0x01, 0x00, 0x00, 1, 2});  // a CDR payload cut short
  const std::string message = read_error(writer.finish());
  EXPECT_THAT(message, HasSubstr("'topic /imu': message 3: Message record at byte"));
  EXPECT_THAT(message, HasSubstr("does not decode as CDR sensor_msgs/msg/Imu"));
  EXPECT_THAT(message, HasSubstr("of the records of the Chunk at byte"));
}

TEST(McapReader, BadMagicIsNotAnMcapFile) {
  auto bytes = imu_file(layout(false, mw::Compression::none), samples(3, 4));
  bytes[1] = 'X';
  EXPECT_THAT(read_error(bytes), HasSubstr("not an MCAP file"));
  EXPECT_THAT(read_error({}), HasSubstr("not an MCAP file"));
}

TEST(McapReader, BytesAfterTheFooterAreRefused) {
  auto bytes = imu_file(layout(false, mw::Compression::none), samples(3, 4));
  // A second copy of the end magic: the file still ends with it, but the Footer
  // is no longer followed by exactly the magic.
  bytes.insert(bytes.end(), mw::Writer::kMagic.begin(), mw::Writer::kMagic.end());
  EXPECT_THAT(read_error(bytes), HasSubstr("follow the Footer record"));
}

}  // namespace
}  // namespace gyronoise::io
