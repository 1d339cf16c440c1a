#pragma once
// The structure of a ROS 1 bag checked before rosbag_storage reads it (docs/bags.md,
// "ROS 1 bags"): rosbag_storage trusts the lengths and offsets it reads inside a chunk
// and crashes on a corrupt one, so every record of the file and of each chunk is walked
// here first, within bounds. Internal to the io library.
#include <string>

#include "bag_formats.hpp"

namespace gyronoise::io::bags {

/// Walks the records of the ROS 1 bag `place.file` (format 2.0): every record's header
/// and data lie inside the file, or inside its chunk; each chunk decompresses (none,
/// bz2, lz4) to the size its header states; each index entry points at the start of a
/// record of the chunk before it; each chunk info points at a chunk. Throws InputError
/// at `place` naming the broken rule and its byte offset.
void check_ros1_bag_structure(const BagPlace& place);

}  // namespace gyronoise::io::bags
