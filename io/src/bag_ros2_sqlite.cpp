// ROS 2 sqlite3 storage (`.db3`) through the sqlite3 C API (docs/bags.md, "ROS 2 sqlite3
// bags"): the file must start with the SQLite header and hold rosbag2's tables
// topics(id, name, type, serialization_format, ...) and messages(id, topic_id, timestamp,
// data); a topic's messages come ordered by timestamp then id, the order `ros2 bag play`
// reads them in (rosbag2's sqlite3 storage plugin), each CDR payload decoded with
// decode_ros2_imu_cdr. The database is opened read-only and never written.
#include <sqlite3.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bag_formats.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::io::bags {

namespace {

constexpr std::string_view kRos2ImuType = "sensor_msgs/msg/Imu";
constexpr std::string_view kCdr = "cdr";
constexpr std::array<char, 16> kSqliteHeader{'S', 'Q', 'L', 'i', 't', 'e', ' ', 'f',
                                             'o', 'r', 'm', 'a', 't', ' ', '3', '\0'};

struct CloseDatabase {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct FinalizeStatement {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Database = std::unique_ptr<sqlite3, CloseDatabase>;
using Statement = std::unique_ptr<sqlite3_stmt, FinalizeStatement>;

/// A big-endian unsigned integer of the SQLite header.
std::uint32_t big_endian(const std::array<unsigned char, 100>& head, std::size_t at,
                         std::size_t bytes) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < bytes; ++i) value = (value << 8) | head[at + i];
  return value;
}

/// The file starts with SQLite's 16-byte header (checked before sqlite3 sees it, so
/// that another file is named as such and not as a "file is not a database"), and is
/// as long as the header says (SQLite's file format: page size at byte 16, the page
/// count at 28, valid when the change counter at 24 equals the one at 92). SQLite reads
/// a missing end of the file as zeros, so without this a cut inside the last page could
/// go unseen. A bag with a -wal file beside it is not measured (its pages may be there).
void check_sqlite_header(const BagPlace& place) {
  std::ifstream in(place.file, std::ios::binary);
  if (!in) throw bag_error(place, "cannot be opened for reading");
  std::array<unsigned char, 100> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const auto got = static_cast<std::size_t>(in.gcount());
  if (got < kSqliteHeader.size() ||
      std::memcmp(head.data(), kSqliteHeader.data(), kSqliteHeader.size()) != 0)
    throw bag_error(place, "is not an SQLite database (no \"SQLite format 3\" header)");
  if (got < head.size()) throw bag_error(place, "is truncated inside its SQLite header");
  std::error_code ec;
  if (std::filesystem::exists(place.file + "-wal", ec)) return;
  const std::uint32_t page_size = big_endian(head, 16, 2) == 1 ? 65536 : big_endian(head, 16, 2);
  const bool count_valid = big_endian(head, 24, 4) == big_endian(head, 92, 4);
  const std::uint64_t expected = std::uint64_t{page_size} * big_endian(head, 28, 4);
  const auto size = std::filesystem::file_size(place.file, ec);
  if (ec || page_size < 512) return;  // SQLite itself refuses such a file
  if ((count_valid && size != expected) || size % page_size != 0)
    throw bag_error(place, "is truncated or padded: " + std::to_string(size) +
                               " bytes, where its SQLite header says " +
                               std::to_string(big_endian(head, 28, 4)) + " pages of " +
                               std::to_string(page_size) + " bytes");
}

Database open_read_only(const BagPlace& place) {
  check_sqlite_header(place);
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(place.file.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  Database db(raw);
  if (rc != SQLITE_OK)
    throw bag_error(place, std::string("cannot be opened as SQLite: ") +
                               (raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc)));
  return db;
}

/// A prepared statement; a missing table or column means the file is no rosbag2 bag.
Statement prepare(sqlite3* db, const char* sql, const BagPlace& place) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &raw, nullptr) != SQLITE_OK) {
    const std::string why = sqlite3_errmsg(db);
    sqlite3_finalize(raw);
    throw bag_error(place, "is not a ROS 2 sqlite3 bag (rosbag2's topics and messages tables): " +
                               why);
  }
  return Statement(raw);
}

/// sqlite3_step, a failure (a corrupt page, a truncated file) as InputError at `place`.
bool step(sqlite3* db, sqlite3_stmt* statement, const BagPlace& place) {
  const int rc = sqlite3_step(statement);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw bag_error(place, std::string("the SQLite database cannot be read: ") + sqlite3_errmsg(db));
}

std::string column_text(sqlite3_stmt* s, int column) {
  const auto* text = sqlite3_column_text(s, column);
  return text ? std::string(reinterpret_cast<const char*>(text),
                            static_cast<std::size_t>(sqlite3_column_bytes(s, column)))
              : std::string();
}

struct TopicRow {
  std::int64_t id = 0;
  std::string name;
  std::string type;
  std::string serialization_format;
};

std::vector<TopicRow> topic_rows(sqlite3* db, const BagPlace& place) {
  auto statement =
      prepare(db, "SELECT id, name, type, serialization_format FROM topics ORDER BY name, id", place);
  std::vector<TopicRow> rows;
  while (step(db, statement.get(), place))
    rows.push_back({.id = sqlite3_column_int64(statement.get(), 0),
                    .name = column_text(statement.get(), 1),
                    .type = column_text(statement.get(), 2),
                    .serialization_format = column_text(statement.get(), 3)});
  // The messages table is checked here too, so that a bag without it is named at once.
  prepare(db, "SELECT id, topic_id, timestamp, data FROM messages LIMIT 0", place);
  return rows;
}

std::uint64_t message_count(sqlite3* db, std::int64_t topic_id, const BagPlace& place) {
  auto statement = prepare(db, "SELECT COUNT(*) FROM messages WHERE topic_id = ?", place);
  sqlite3_bind_int64(statement.get(), 1, topic_id);
  step(db, statement.get(), place);
  return static_cast<std::uint64_t>(sqlite3_column_int64(statement.get(), 0));
}

std::vector<ImuTopic> imu_topics_of(sqlite3* db, const std::vector<TopicRow>& rows,
                                    const BagPlace& place) {
  std::vector<ImuTopic> topics;
  for (const auto& row : rows)
    if (row.type == kRos2ImuType)
      topics.push_back({.name = row.name,
                        .type = row.type,
                        .message_count = message_count(db, row.id, place)});
  return topics;  // the query's name order
}

std::string listed(const std::vector<ImuTopic>& topics) {
  if (topics.empty()) return "the bag has no sensor_msgs/msg/Imu topic";
  std::string list = "its sensor_msgs/msg/Imu topics are";
  for (const auto& t : topics) list += " " + text::shown(t.name);
  return list;
}

/// The row of the topic asked for, checked to be CDR sensor_msgs/msg/Imu.
TopicRow chosen_topic(sqlite3* db, const BagPlace& place) {
  const auto rows = topic_rows(db, place);
  const TopicRow* chosen = nullptr;
  for (const auto& row : rows)
    if (row.name == place.topic) {
      if (chosen) throw bag_error(place, "the topics table names the topic twice");
      chosen = &row;
    }
  if (!chosen)
    throw bag_error(place, "no such topic in the bag; " + listed(imu_topics_of(db, rows, place)));
  if (chosen->type != kRos2ImuType)
    throw bag_error(place, "the topic's type is " + text::shown(chosen->type) + ", not " +
                               std::string(kRos2ImuType));
  if (chosen->serialization_format != kCdr)
    throw bag_error(place, "the topic's serialization_format is " +
                               text::shown(chosen->serialization_format) + ", not cdr");
  return *chosen;
}

/// Message `index` of the current row: its timestamp (the record time) and its payload.
ImuMessage decoded_row(sqlite3_stmt* s, const BagPlace& place) {
  if (sqlite3_column_type(s, 0) != SQLITE_INTEGER)
    throw bag_error(place, "its timestamp is not an integer");
  const int type = sqlite3_column_type(s, 1);
  if (type != SQLITE_BLOB && type != SQLITE_TEXT)
    throw bag_error(place, "its data is not a blob");
  const auto* data = static_cast<const unsigned char*>(sqlite3_column_blob(s, 1));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s, 1));
  ImuMessage message = decode_ros2_imu_cdr(data, size, place);
  message.index = *place.message;
  message.receive_time_ns = sqlite3_column_int64(s, 0);
  return message;
}

}  // namespace

std::vector<ImuTopic> ros2_sqlite3_imu_topics(const std::string& path) {
  const std::string no_topic;
  const BagPlace place{path, no_topic};
  const Database db = open_read_only(place);
  return imu_topics_of(db.get(), topic_rows(db.get(), place), place);
}

void read_ros2_sqlite3_imu(const std::string& path, const std::string& topic,
                           const ImuVisitor& visit) {
  BagPlace place{path, topic};
  const Database db = open_read_only(place);
  const TopicRow row = chosen_topic(db.get(), place);
  // Ordered as rosbag2's sqlite3 storage reads (and `ros2 bag play` plays) a bag.
  auto statement = prepare(db.get(),
                           "SELECT timestamp, data FROM messages WHERE topic_id = ? "
                           "ORDER BY timestamp, id",
                           place);
  sqlite3_bind_int64(statement.get(), 1, row.id);
  std::uint64_t index = 0;
  for (;; ++index) {
    place.message = index;
    if (!step(db.get(), statement.get(), place)) break;
    visit(decoded_row(statement.get(), place));
  }
  if (index == 0) {
    place.message.reset();
    throw bag_error(place, "the topic has no messages");
  }
}

}  // namespace gyronoise::io::bags
