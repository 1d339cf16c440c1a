#pragma once
// What the bag reader tests share (GoogleTest's side of tests/io/ros_bag_writers.hpp,
// which the benchmarks include too and so stays free of GoogleTest): a fixture with a
// fresh scratch directory per test, and the check that messages read back equal the
// series written, to the last bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "gyronoise/io/imu_bag.hpp"
#include "io/ros_bag_writers.hpp"

namespace gyronoise::test {

/// A fresh directory per test (`dir_`, named by the suite, the process and the test),
/// removed afterwards; path(name) is a file in it.
class BagReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / ("gn_" + std::string(info->test_suite_name()) + "_" +
                                                     std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

/// The messages read are the series written, in order: index, header stamp, receive
/// time and the six values, the values compared with EQ on purpose (the last bit).
inline void expect_equals_series(const std::vector<io::ImuMessage>& read, const ImuSeries& written) {
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    ASSERT_EQ(read[i].index, i);
    ASSERT_EQ(read[i].header_stamp_ns, written.stamp_ns[i]) << i;
    ASSERT_EQ(read[i].receive_time_ns, written.receive_ns[i]) << i;
    for (std::size_t k = 0; k < 6; ++k)
      ASSERT_EQ(read[i].values[k], written.values[k][i]) << "message " << i << " value " << k;
  }
}

}  // namespace gyronoise::test
