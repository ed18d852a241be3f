#pragma once

// A structural check of a ROS 1 bag (format 2.0) before librosbag reads it: librosbag trusts the
// lengths, offsets and counts it finds and aborts or reads out of bounds on some damaged files.

#include <filesystem>

namespace gridfuse::drivers {

/// Walks every record of the bag at `file` and checks what librosbag will rely on: the magic
/// line; each record's header and data lengths, and its header fields, inside the file; the bag
/// header's index position on a record; chunk-info positions on chunk records and their counts
/// matching their data; for uncompressed chunks, the records inside and the index entries'
/// offsets within them; connection ids below the bag header's connection count.
///
/// Not checked: the contents of bz2 / lz4 compressed chunks (left to librosbag and its
/// decompressors), and message payloads (decoded by this driver with bounds checks).
/// @throws DataError naming the file and the byte offset of the first problem.
void checkBagStructure(const std::filesystem::path& file);

}  // namespace gridfuse::drivers
