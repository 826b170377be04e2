// Byte-level checks and repairs libhdf5 1.10.8 needs from us: a file's global heap
// collections checked before it reads a variable-length string, and the superblock checksum
// of a file image. Internal to src/io/hdf5.cpp; not a reader.
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <filesystem>
#include <string>

namespace oobleck::hdf5 {

// Every global heap collection ("GCOL") in the file walks to its end the way libhdf5 1.10
// walks it (a zeroed free-space object makes libhdf5 loop forever; an oversized object makes
// it read past the collection). length_size: the file's bytes per length field (8 usually).
// "GCOL" found inside other data is checked too: a false alarm refuses, it never hangs.
bool global_heaps_well_formed(const std::filesystem::path& file, std::size_t length_size);

// Bytes per length field ("size of lengths" in the superblock) of the file holding `object`;
// 0 if HDF5 cannot say.
std::size_t file_length_size(hid_t object);

// H5Fget_file_image of an in-memory file with a version 2 or 3 superblock (the 1.10 format)
// returns the superblock with a stale checksum, so the file saved from it cannot be opened:
// recomputes it (Jenkins' lookup3, what HDF5 uses). Other superblock versions are left alone.
void repair_superblock_checksum(std::string& image);

}  // namespace oobleck::hdf5
