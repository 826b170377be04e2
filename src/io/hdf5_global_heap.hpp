// Whether a file's global heap collections are well formed, checked byte by byte before
// libhdf5 reads a variable-length string from one. Internal to src/io/hdf5.cpp; not a reader.
#pragma once

#include <cstddef>
#include <filesystem>

namespace oobleck::hdf5 {

// Every global heap collection ("GCOL") in the file walks to its end the way libhdf5 1.10
// walks it (a zeroed free-space object makes libhdf5 loop forever; an oversized object makes
// it read past the collection). length_size: the file's bytes per length field (8 usually).
// "GCOL" found inside other data is checked too: a false alarm refuses, it never hangs.
bool global_heaps_well_formed(const std::filesystem::path& file, std::size_t length_size);

}  // namespace oobleck::hdf5
